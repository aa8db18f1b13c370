// Token roles on both ports of one TLS server: the gRPC port's token
// processor and the HTTP port apply the same table (server/roles.h).
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/server.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/tls_files.h"

// After Eigen (through server.h): httplib.h brings in <resolv.h>, whose
// _res macro breaks Eigen's headers.
#include <httplib.h>

namespace roboemu::testing {
namespace {

using ::testing::HasSubstr;

constexpr char kViewer[] = "v1ewer-token";
constexpr char kTrainer[] = "tra1ner-token";
constexpr char kAdmin[] = "adm1n-token";

// A job that ends at once.
v1::StartJobRequest TinyJob() {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_max_cycles(2);
  request.mutable_options()->set_training_patterns(20);
  request.mutable_options()->set_test_patterns(10);
  return request;
}

class PortRolesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<TlsFiles> tls = MakeTlsFiles(dir_);
    ASSERT_THAT(tls, IsOk());
    tls_ = *tls;
    const std::string tokens = dir_.File("tokens");
    std::ofstream(tokens) << "# roles\n"
                          << kViewer << " viewer\n"
                          << kTrainer << " trainer\n"
                          << kAdmin << " admin\n";
    server::Server::Options options;
    options.listen_address = "127.0.0.1:0";
    options.http_listen_address = "127.0.0.1:0";
    options.store_path = ":memory:";
    options.pool_threads = 1;
    options.security.tls_cert_path = tls_.cert;
    options.security.tls_key_path = tls_.key;
    absl::StatusOr<server::TokenTable> table =
        server::TokenTable::ReadFile(tokens);
    ASSERT_THAT(table, IsOk());
    options.security.tokens = *std::move(table);
    absl::StatusOr<std::unique_ptr<server::Server>> server =
        server::Server::Start(options);
    ASSERT_THAT(server, IsOk());
    server_ = *std::move(server);
  }

  std::unique_ptr<v1::Trainer::Stub> Trainer(const std::string& token) {
    std::ifstream in(tls_.cert);
    std::ostringstream pem;
    pem << in.rdbuf();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = pem.str();
    std::shared_ptr<grpc::ChannelCredentials> credentials =
        grpc::SslCredentials(ssl);
    if (!token.empty()) {
      credentials = grpc::CompositeChannelCredentials(
          credentials, grpc::AccessTokenCredentials(token));
    }
    return v1::Trainer::NewStub(grpc::CreateChannel(
        absl::StrCat("127.0.0.1:", server_->port()), credentials));
  }

  static std::unique_ptr<grpc::ClientContext> Context() {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
    return context;
  }

  // An HTTPS request to the HTTP port; `token` empty sends no header.
  httplib::Result Http(const std::string& method, const std::string& path,
                       const std::string& token, const std::string& body = "") {
    httplib::SSLClient client("127.0.0.1", server_->http_port());
    client.set_ca_cert_path(tls_.cert.c_str());
    client.enable_server_certificate_verification(true);
    client.set_read_timeout(10, 0);
    httplib::Headers headers;
    if (!token.empty()) {
      headers.emplace("Authorization", absl::StrCat("Bearer ", token));
    }
    if (method == "POST") {
      return client.Post(path.c_str(), headers, body, "application/json");
    }
    return client.Get(path.c_str(), headers);
  }

  TempDir dir_;
  TlsFiles tls_;
  std::unique_ptr<server::Server> server_;
};

TEST_F(PortRolesTest, GrpcPortChecksEachRole) {
  v1::ListJobsResponse list;
  EXPECT_TRUE(Trainer(kViewer)
                  ->ListJobs(Context().get(), v1::ListJobsRequest(), &list)
                  .ok());
  v1::StartJobResponse started;
  const grpc::Status denied =
      Trainer(kViewer)->StartJob(Context().get(), TinyJob(), &started);
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(denied.error_message(), HasSubstr("role viewer may not call "
                                                "roboemu.v1.Trainer/StartJob"));
  ASSERT_TRUE(
      Trainer(kTrainer)->StartJob(Context().get(), TinyJob(), &started).ok());

  // Wait for the job to finish, then only admin may delete it.
  v1::GetJobRequest get;
  get.set_job_id(started.job_id());
  v1::Job job;
  const absl::Time deadline = absl::Now() + absl::Seconds(60);
  while (absl::Now() < deadline) {
    ASSERT_TRUE(Trainer(kViewer)->GetJob(Context().get(), get, &job).ok());
    if (job.state() == v1::JOB_STATE_SUCCEEDED) break;
    absl::SleepFor(absl::Milliseconds(20));
  }
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED);
  v1::DeleteJobRequest remove;
  remove.set_job_id(started.job_id());
  v1::DeleteJobResponse removed;
  const grpc::Status trainer_delete =
      Trainer(kTrainer)->DeleteJob(Context().get(), remove, &removed);
  EXPECT_EQ(trainer_delete.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(trainer_delete.error_message(),
              HasSubstr("role trainer may not call "
                        "roboemu.v1.Trainer/DeleteJob"));
  EXPECT_TRUE(
      Trainer(kAdmin)->DeleteJob(Context().get(), remove, &removed).ok());

  EXPECT_EQ(Trainer("")
                ->ListJobs(Context().get(), v1::ListJobsRequest(), &list)
                .error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Trainer("wrong-token")
                ->ListJobs(Context().get(), v1::ListJobsRequest(), &list)
                .error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(PortRolesTest, HttpPortChecksEachRole) {
  httplib::Result viewer_list = Http("GET", "/api/jobs", kViewer);
  ASSERT_TRUE(viewer_list);
  EXPECT_EQ(viewer_list->status, 200);
  EXPECT_THAT(viewer_list->body, HasSubstr("\"jobs\""));

  const std::string body = R"({"preset": "en1v4", "options": {
      "max_cycles": 2, "training_patterns": 20, "test_patterns": 10}})";
  httplib::Result viewer_start = Http("POST", "/api/jobs", kViewer, body);
  ASSERT_TRUE(viewer_start);
  EXPECT_EQ(viewer_start->status, 403);
  EXPECT_EQ(viewer_start->get_header_value("Content-Type"), "application/json");
  EXPECT_THAT(viewer_start->body,
              HasSubstr("\"status\": \"PERMISSION_DENIED\""));
  EXPECT_THAT(viewer_start->body, HasSubstr("role viewer may not call "
                                            "roboemu.v1.Trainer/StartJob"));

  httplib::Result trainer_start = Http("POST", "/api/jobs", kTrainer, body);
  ASSERT_TRUE(trainer_start);
  EXPECT_EQ(trainer_start->status, 200);
  EXPECT_THAT(trainer_start->body, HasSubstr("\"job_id\""));

  for (const std::string token : {"", "wrong-token"}) {
    httplib::Result anonymous = Http("GET", "/api/jobs", token);
    ASSERT_TRUE(anonymous);
    EXPECT_EQ(anonymous->status, 401) << token;
    EXPECT_THAT(anonymous->body, HasSubstr("\"status\": \"UNAUTHENTICATED\""));
    EXPECT_THAT(anonymous->body, ::testing::Not(HasSubstr("\"jobs\"")));
  }
  // /metrics: the same rules, role viewer.
  httplib::Result metrics = Http("GET", "/metrics", kViewer);
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_THAT(metrics->body, HasSubstr("# TYPE roboemu_jobs gauge\n"));
  httplib::Result anonymous_metrics = Http("GET", "/metrics", "");
  ASSERT_TRUE(anonymous_metrics);
  EXPECT_EQ(anonymous_metrics->status, 401);
  EXPECT_THAT(anonymous_metrics->body, ::testing::Not(HasSubstr("roboemu_")));

  // The pages themselves hold no data and load without a token.
  httplib::Result page = Http("GET", "/", "");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_THAT(page->body, HasSubstr("<table id=\"jobs\">"));
}

}  // namespace
}  // namespace roboemu::testing
