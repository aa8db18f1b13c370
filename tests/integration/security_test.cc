// Transport security end to end: a TLS server with a certificate made by
// openssl for this test, the bearer-token check, the open health service,
// and roboemu-server's refusal of an unprotected non-loopback address.
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/server.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/tls_files.h"

namespace roboemu::testing {
namespace {

using ::grpc::health::v1::Health;
using ::grpc::health::v1::HealthCheckRequest;
using ::grpc::health::v1::HealthCheckResponse;

constexpr char kToken[] = "correct-horse-battery-staple";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `command` in sh and returns its exit status (-1 if it did not exit
// normally).
int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<TlsFiles> tls = MakeTlsFiles(dir_);
    ASSERT_THAT(tls, IsOk());
    cert_ = tls->cert;
    key_ = tls->key;
    std::ofstream(dir_.File("token")) << kToken << "\n";
    std::ofstream(dir_.File("wrong")) << "correct-horse-battery-stapl3\n";
    server::Server::Options options;
    options.listen_address = "127.0.0.1:0";
    options.store_path = ":memory:";
    options.pool_threads = 1;
    options.security.tls_cert_path = cert_;
    options.security.tls_key_path = key_;
    options.security.token = kToken;
    absl::StatusOr<std::unique_ptr<server::Server>> server =
        server::Server::Start(options);
    ASSERT_THAT(server, IsOk());
    server_ = *std::move(server);
    address_ = absl::StrCat("127.0.0.1:", server_->port());
  }

  std::shared_ptr<grpc::Channel> TlsChannel(const std::string& token = "") {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadAll(cert_);
    std::shared_ptr<grpc::ChannelCredentials> credentials =
        grpc::SslCredentials(ssl);
    if (!token.empty()) {
      credentials = grpc::CompositeChannelCredentials(
          credentials, grpc::AccessTokenCredentials(token));
    }
    return grpc::CreateChannel(address_, credentials);
  }

  static grpc::Status ListJobs(const std::shared_ptr<grpc::Channel>& channel) {
    auto stub = v1::Trainer::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
    v1::ListJobsResponse response;
    return stub->ListJobs(&context, v1::ListJobsRequest(), &response);
  }

  static grpc::Status Check(const std::shared_ptr<grpc::Channel>& channel,
                            HealthCheckResponse* response) {
    auto stub = Health::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
    return stub->Check(&context, HealthCheckRequest(), response);
  }

  // Runs `roboemu args --server ADDR --timeout 10`; returns its exit code
  // (-1 if it did not exit normally).
  int Cli(const std::string& args, const CliOptions& options = {}) {
    std::vector<std::string> argv = SplitArgs(args);
    argv.insert(argv.end(), {"--server", address_, "--timeout", "10"});
    const CliResult result = RunCli(argv, options);
    return result.exited ? result.exit_code : -1;
  }

  TempDir dir_;
  std::string cert_, key_, address_;
  std::unique_ptr<server::Server> server_;
};

TEST_F(SecurityTest, RightTokenOverTlsSucceeds) {
  EXPECT_TRUE(ListJobs(TlsChannel(kToken)).ok());
}

TEST_F(SecurityTest, MissingTokenIsUnauthenticated) {
  EXPECT_EQ(ListJobs(TlsChannel()).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(SecurityTest, WrongTokenIsUnauthenticated) {
  EXPECT_EQ(ListJobs(TlsChannel("correct-horse-battery-stapl3")).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // A prefix of the right token is wrong too.
  EXPECT_EQ(ListJobs(TlsChannel("correct-horse")).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(SecurityTest, HealthNeedsNoToken) {
  HealthCheckResponse response;
  ASSERT_TRUE(Check(TlsChannel(), &response).ok());
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);
}

TEST_F(SecurityTest, PlaintextClientFails) {
  auto channel =
      grpc::CreateChannel(address_, grpc::InsecureChannelCredentials());
  HealthCheckResponse response;
  EXPECT_EQ(Check(channel, &response).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, ClientTrustingAnotherCaFails) {
  // A second, unrelated self-signed certificate as the only trusted root.
  const std::string other = dir_.File("other.pem");
  ASSERT_EQ(RunShell(absl::StrCat("openssl req -x509 -newkey rsa:2048 -nodes "
                                  "-days 1 -subj /CN=localhost -keyout ",
                                  dir_.File("other.key"), " -out ", other,
                                  " 2>/dev/null")),
            0);
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadAll(other);
  auto channel = grpc::CreateChannel(address_, grpc::SslCredentials(ssl));
  HealthCheckResponse response;
  EXPECT_EQ(Check(channel, &response).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, CliHealthAndToken) {
  const std::string ca = absl::StrCat(" --tls-ca ", cert_);
  EXPECT_EQ(Cli(absl::StrCat("health", ca)), 0);
  EXPECT_EQ(Cli("health"), 1);  // plaintext
  EXPECT_EQ(Cli(absl::StrCat("jobs", ca)), 1);
  EXPECT_EQ(Cli(absl::StrCat("jobs", ca, " --token-file ", dir_.File("wrong"))),
            1);
  EXPECT_EQ(Cli(absl::StrCat("jobs", ca, " --token-file ", dir_.File("token"))),
            0);
  CliOptions with_token;
  with_token.env = {{"ROBOEMU_TOKEN", kToken}};
  EXPECT_EQ(Cli(absl::StrCat("jobs", ca), with_token), 0);
}

TEST(ServerBinarySecurityTest, RefusesUnprotectedNonLoopbackAddress) {
  TempDir dir;
  // Exits 2 (a usage error) before binding anything.
  EXPECT_EQ(RunShell(absl::StrCat(ROBOEMU_SERVER_BINARY,
                                  " --listen 0.0.0.0:0 --db :memory: 2>",
                                  dir.File("err"))),
            2);
  EXPECT_THAT(ReadAll(dir.File("err")),
              ::testing::HasSubstr("0.0.0.0:0 is not a loopback address"));
  // A token without TLS is refused too: it would travel in plaintext.
  EXPECT_EQ(
      RunShell(absl::StrCat("ROBOEMU_TOKEN=x ", ROBOEMU_SERVER_BINARY,
                            " --listen 0.0.0.0:0 --db :memory: 2>/dev/null")),
      2);
}

TEST(ServerBinarySecurityTest, InsecureAllowsNonLoopbackAddress) {
  TempDir dir;
  const std::string port_file = dir.File("port");
  std::vector<std::string> args = {
      ROBOEMU_SERVER_BINARY, "--listen=0.0.0.0:0",
      "--insecure",          "--db=:memory:",
      "--threads=1",         absl::StrCat("--port_file=", port_file)};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int port = 0;
  const absl::Time deadline = absl::Now() + absl::Seconds(30);
  while (port == 0 && absl::Now() < deadline) {
    std::ifstream in(port_file);
    if (!(in >> port)) port = 0;
    if (port == 0) absl::SleepFor(absl::Milliseconds(20));
  }
  ASSERT_GT(port, 0) << "no port file";
  auto stub = Health::NewStub(grpc::CreateChannel(
      absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
  HealthCheckResponse response;
  const grpc::Status status =
      stub->Check(&context, HealthCheckRequest(), &response);
  kill(pid, SIGTERM);
  int wait_status = 0;
  ASSERT_EQ(waitpid(pid, &wait_status, 0), pid);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);
  EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0);
}

// What a client controls: the size of a request.
TEST(ServerLimitsTest, RequestsAboveMaxReceiveMessageBytesAreRefused) {
  server::Server::Options options;
  options.listen_address = "127.0.0.1:0";
  options.store_path = ":memory:";
  options.pool_threads = 1;
  options.max_receive_message_bytes = 4 << 10;
  absl::StatusOr<std::unique_ptr<server::Server>> server =
      server::Server::Start(options);
  ASSERT_THAT(server, IsOk());
  auto stub = v1::Trainer::NewStub(
      grpc::CreateChannel(absl::StrCat("127.0.0.1:", (*server)->port()),
                          grpc::InsecureChannelCredentials()));
  auto list = [&](size_t token_bytes) {
    v1::ListJobsRequest request;
    request.set_page_token(std::string(token_bytes, 'x'));
    grpc::ClientContext context;
    context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
    v1::ListJobsResponse response;
    return stub->ListJobs(&context, request, &response).error_code();
  };
  // 5 KiB is over 4 KiB: refused before the handler.
  EXPECT_EQ(list(5 << 10), grpc::StatusCode::RESOURCE_EXHAUSTED);
  // 3 KiB reaches the handler, which rejects the made-up page token (and
  // echoes it: kept small, under the client's 8 KiB metadata limit).
  EXPECT_EQ(list(3 << 10), grpc::StatusCode::INVALID_ARGUMENT);
}

// A server reached only in process, on an in-memory store.
server::Server::Options InProcessOptions() {
  server::Server::Options options;
  options.listen_address = "";
  options.store_path = ":memory:";
  options.pool_threads = 1;
  return options;
}

TEST(ServerLimitsTest, JobsAboveTheLimitsAreRefusedNamingTheLimit) {
  server::Server::Options options = InProcessOptions();
  options.manager.max_hidden_units = 10;
  options.manager.max_patterns_per_set = 100;
  absl::StatusOr<std::unique_ptr<server::Server>> server =
      server::Server::Start(options);
  ASSERT_THAT(server, IsOk());
  auto stub = v1::Trainer::NewStub((*server)->InProcessChannel());
  auto start = [&](int hidden, int training, int test, std::string* message) {
    v1::StartJobRequest request;
    request.set_preset("en1v4");
    request.mutable_options()->set_hidden_units(hidden);
    request.mutable_options()->set_training_patterns(training);
    request.mutable_options()->set_test_patterns(test);
    request.mutable_options()->set_max_cycles(1);
    grpc::ClientContext context;
    v1::StartJobResponse response;
    const grpc::Status status = stub->StartJob(&context, request, &response);
    *message = status.error_message();
    return status.error_code();
  };
  std::string message;
  EXPECT_EQ(start(10, 100, 100, &message), grpc::StatusCode::OK) << message;
  EXPECT_EQ(start(11, 100, 100, &message), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(message, ::testing::HasSubstr("max_hidden_units"));
  EXPECT_THAT(message, ::testing::HasSubstr("got 11"));
  EXPECT_EQ(start(10, 101, 100, &message), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(message, ::testing::HasSubstr("training_patterns"));
  EXPECT_EQ(start(10, 100, 101, &message), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(message, ::testing::HasSubstr("test_patterns"));
  EXPECT_THAT(message, ::testing::HasSubstr("max_patterns_per_set"));
}

TEST(ServerLimitsTest, QueriesAboveMaxQueryRowsAreRefused) {
  server::Server::Options options = InProcessOptions();
  options.max_query_rows = 2;
  absl::StatusOr<std::unique_ptr<server::Server>> server =
      server::Server::Start(options);
  ASSERT_THAT(server, IsOk());
  auto stub = v1::Emulators::NewStub((*server)->InProcessChannel());
  auto query = [&](int rows, std::string* message) {
    v1::QueryRequest request;
    request.set_model_id("model-none");
    for (int i = 0; i < rows; ++i) request.add_inputs()->add_values(1.0);
    grpc::ClientContext context;
    v1::QueryResponse response;
    const grpc::Status status = stub->Query(&context, request, &response);
    *message = status.error_message();
    return status.error_code();
  };
  std::string message;
  EXPECT_EQ(query(3, &message), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(message, ::testing::HasSubstr("max_query_rows"));
  EXPECT_THAT(message, ::testing::HasSubstr("got 3"));
  // Two rows pass the limit and reach the (empty) registry.
  EXPECT_EQ(query(2, &message), grpc::StatusCode::NOT_FOUND) << message;
}

TEST(ServerLimitsTest, MaxReceiveMessageBytesMustBePositive) {
  server::Server::Options options = InProcessOptions();
  options.max_receive_message_bytes = 0;
  EXPECT_THAT(server::Server::Start(options),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::HasSubstr("max_receive_message_bytes")));
}

}  // namespace
}  // namespace roboemu::testing
