// The HTTP port of an in-process server without tokens: /metrics after
// known activity, the event stream of a job, the curve and render
// endpoints.
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "tests/testing/test_server.h"
#include "tests/testing/trainer_calls.h"

// After Eigen (through test_server.h): httplib.h brings in <resolv.h>,
// whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace roboemu::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

server::Server::Options HttpOptions() {
  server::Server::Options options = TestServer::DefaultOptions();
  options.http_listen_address = "127.0.0.1:0";
  return options;
}

v1::StartJobRequest Job(int64_t cycles) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  request.mutable_options()->set_max_cycles(cycles);
  request.mutable_options()->set_training_patterns(40);
  request.mutable_options()->set_test_patterns(20);
  request.mutable_options()->set_report_every(1);
  return request;
}

std::string Get(int port, const std::string& path) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(30, 0);
  httplib::Result result = client.Get(path.c_str());
  EXPECT_TRUE(result) << path;
  if (!result) return "";
  EXPECT_EQ(result->status, 200) << path << ": " << result->body;
  return result->body;
}

// The samples of a scrape: "name{labels}" -> value, and the names that
// have both a HELP and a TYPE line.
struct Scrape {
  std::map<std::string, double> samples;
  std::map<std::string, std::string> types;
  std::map<std::string, int> help_lines;
};

Scrape ParseScrape(const std::string& text) {
  Scrape scrape;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    std::vector<std::string> fields = absl::StrSplit(line, ' ');
    if (fields[0] == "#") {
      EXPECT_GE(fields.size(), 4u) << line;
      if (fields[1] == "TYPE") scrape.types[fields[2]] = fields[3];
      if (fields[1] == "HELP") ++scrape.help_lines[fields[2]];
      continue;
    }
    EXPECT_EQ(fields.size(), 2u) << line;
    double value = 0;
    EXPECT_TRUE(absl::SimpleAtod(fields[1], &value)) << line;
    scrape.samples[fields[0]] = value;
  }
  return scrape;
}

TEST(HttpMetricsTest, ScrapeAfterKnownActivity) {
  TestServer server(HttpOptions());
  constexpr int kCycles = 7, kQueries = 3, kRows = 4;
  auto trainer = server.trainer();
  const std::string id = StartJob(trainer.get(), Job(kCycles));
  const v1::Job job = WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED);
  ASSERT_FALSE(job.model_id().empty());
  auto emulators = server.emulators();
  for (int q = 0; q < kQueries; ++q) {
    v1::QueryRequest query;
    query.set_model_id(job.model_id());
    for (int r = 0; r < kRows; ++r) {
      v1::Row* row = query.add_inputs();
      for (double v : {2.0 + r, 2.0, 0.1 * q}) row->add_values(v);
    }
    grpc::ClientContext context;
    v1::QueryResponse response;
    ASSERT_TRUE(emulators->Query(&context, query, &response).ok());
  }

  const Scrape scrape =
      ParseScrape(Get(server.server().http_port(), "/metrics"));
  const std::map<std::string, std::string> types = {
      {"roboemu_jobs", "gauge"},
      {"roboemu_job_cycles_per_second", "gauge"},
      {"roboemu_pool_busy_ratio", "gauge"},
      {"roboemu_queue_depth", "gauge"},
      {"roboemu_query_duration_seconds", "histogram"},
      {"roboemu_query_rows_total", "counter"},
      {"roboemu_curve_points_written_total", "counter"},
      {"roboemu_store_bytes", "gauge"},
  };
  EXPECT_EQ(scrape.types, types);
  for (const auto& [name, type] : types) {
    EXPECT_EQ(scrape.help_lines.count(name) ? scrape.help_lines.at(name) : 0, 1)
        << name;
  }
  const std::map<std::string, double>& s = scrape.samples;
  EXPECT_EQ(s.at("roboemu_jobs{state=\"succeeded\"}"), 1);
  for (const char* state :
       {"queued", "running", "stopped", "failed", "interrupted"}) {
    EXPECT_EQ(s.at(absl::StrCat("roboemu_jobs{state=\"", state, "\"}")), 0)
        << state;
  }
  // One point per cycle (report_every 1), each stored once.
  EXPECT_EQ(s.at("roboemu_curve_points_written_total"), kCycles);
  EXPECT_EQ(s.at("roboemu_query_rows_total"), kQueries * kRows);
  EXPECT_EQ(s.at("roboemu_query_duration_seconds_count"), kQueries);
  EXPECT_EQ(s.at("roboemu_query_duration_seconds_bucket{le=\"+Inf\"}"),
            kQueries);
  EXPECT_GT(s.at("roboemu_query_duration_seconds_sum"), 0);
  double previous = 0;
  for (double bound : server::ServerMetrics::QueryDurationBuckets()) {
    const double count =
        s.at(absl::StrCat("roboemu_query_duration_seconds_bucket{le=\"",
                          server::MetricsRegistry::FormatValue(bound), "\"}"));
    EXPECT_GE(count, previous) << bound;
    previous = count;
  }
  EXPECT_EQ(s.at("roboemu_queue_depth"), 0);
  EXPECT_GE(s.at("roboemu_pool_busy_ratio"), 0);
  EXPECT_LE(s.at("roboemu_pool_busy_ratio"), 1);
  // No job is running, so no per-job rate.
  for (const auto& [sample, value] : s) {
    EXPECT_THAT(sample, ::testing::Not(StartsWith("roboemu_job_cycles")));
  }
  grpc::ClientContext context;
  v1::ServerStatusResponse status;
  ASSERT_TRUE(
      trainer->ServerStatus(&context, v1::ServerStatusRequest(), &status).ok());
  EXPECT_EQ(s.at("roboemu_store_bytes"), status.store_bytes());
}

TEST(HttpMetricsTest, RunningJobHasItsRate) {
  TestServer server(HttpOptions());
  auto trainer = server.trainer();
  // Long enough to be scraped while it runs; stopped below.
  v1::StartJobRequest request = Job(100000);
  const std::string id = StartJob(trainer.get(), request);
  WaitUntil(trainer.get(), id, [](const v1::Job& job) {
    return job.state() == v1::JOB_STATE_RUNNING && job.cycles() > 0;
  });
  const std::string sample =
      absl::StrCat("roboemu_job_cycles_per_second{job_id=\"", id, "\"}");
  const Scrape scrape =
      ParseScrape(Get(server.server().http_port(), "/metrics"));
  ASSERT_EQ(scrape.samples.count(sample), 1u);
  EXPECT_GT(scrape.samples.at(sample), 0);
  EXPECT_EQ(scrape.samples.at("roboemu_jobs{state=\"running\"}"), 1);
  v1::StopJobRequest stop;
  stop.set_job_id(id);
  grpc::ClientContext context;
  v1::Job stopped;
  ASSERT_TRUE(trainer->StopJob(&context, stop, &stopped).ok());
  WaitForState(trainer.get(), id, v1::JOB_STATE_STOPPED);
}

TEST(HttpApiTest, EventStreamSendsTheCurveThenTheFinalJob) {
  TestServer server(HttpOptions());
  constexpr int kCycles = 5;
  auto trainer = server.trainer();
  const std::string id = StartJob(trainer.get(), Job(kCycles));
  // Read while it trains or after: the same points either way.
  const std::string stream = Get(server.server().http_port(),
                                 absl::StrCat("/api/jobs/", id, "/events"));
  std::vector<std::string> events =
      absl::StrSplit(stream, "\n\n", absl::SkipEmpty());
  ASSERT_EQ(events.size(), kCycles + 1u) << stream;
  for (int i = 0; i < kCycles; ++i) {
    EXPECT_THAT(events[i], StartsWith("data: {\"cycle\":\""));
    EXPECT_THAT(events[i],
                HasSubstr(absl::StrCat("\"cycle\":\"", i + 1, "\"")));
  }
  EXPECT_THAT(events.back(), StartsWith("event: final\ndata: {"));
  EXPECT_THAT(events.back(), HasSubstr("\"state\":\"JOB_STATE_SUCCEEDED\""));

  // From a later cycle: only the rest.
  const std::string tail =
      Get(server.server().http_port(),
          absl::StrCat("/api/jobs/", id, "/events?from_cycle=4"));
  EXPECT_EQ(
      std::vector<std::string>(absl::StrSplit(tail, "\n\n", absl::SkipEmpty()))
          .size(),
      3u);
}

TEST(HttpApiTest, CurveJobsModelsAndRender) {
  TestServer server(HttpOptions());
  const int port = server.server().http_port();
  auto trainer = server.trainer();
  const std::string id = StartJob(trainer.get(), Job(6));
  const v1::Job job = WaitForState(trainer.get(), id, v1::JOB_STATE_SUCCEEDED);

  const std::string curve =
      Get(port, absl::StrCat("/api/jobs/", id, "/curve?from_cycle=5"));
  EXPECT_THAT(curve, HasSubstr("\"cycle\":\"5\""));
  EXPECT_THAT(curve, HasSubstr("\"cycle\":\"6\""));
  EXPECT_THAT(curve, ::testing::Not(HasSubstr("\"cycle\":\"4\"")));
  EXPECT_THAT(curve, HasSubstr("\"next_from_cycle\": \"7\""));
  EXPECT_THAT(Get(port, "/api/jobs"), HasSubstr(absl::StrCat("\"id\":\"", id)));
  EXPECT_THAT(Get(port, absl::StrCat("/api/models/", job.model_id())),
              HasSubstr("\"network_outputs\":34"));

  // en1: 34 sensors, each drawn twice (exact and network).
  const std::string svg = Get(port, absl::StrCat("/api/models/", job.model_id(),
                                                 "/render?x=3&y=2&theta=0.2"));
  EXPECT_THAT(svg, StartsWith("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  size_t exact = 0, network = 0;
  for (size_t at = 0; (at = svg.find("class=\"beam ", at)) != std::string::npos;
       ++at) {
    if (svg.compare(at, 17, "class=\"beam exact") == 0) ++exact;
    if (svg.compare(at, 19, "class=\"beam network") == 0) ++network;
  }
  EXPECT_EQ(exact, 34u);
  EXPECT_EQ(network, 34u);

  httplib::Client client("127.0.0.1", port);
  httplib::Result missing = client.Get("/api/jobs/job-none");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_THAT(missing->body, HasSubstr("\"status\": \"NOT_FOUND\""));
  httplib::Result bad = client.Get(
      absl::StrCat("/api/models/", job.model_id(), "/render?theta=north")
          .c_str());
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_THAT(bad->body, HasSubstr("theta: must be a finite number"));

  // Rollouts are for controllers: an emulator, an unknown id and a bad
  // parameter each get their error, naming the field.
  const std::string rollout =
      absl::StrCat("/api/models/", job.model_id(), "/rollout");
  httplib::Result emulator = client.Get(rollout.c_str());
  ASSERT_TRUE(emulator);
  EXPECT_EQ(emulator->status, 400);
  EXPECT_THAT(emulator->body, HasSubstr("controller_model_id: "));
  httplib::Result unknown = client.Get("/api/models/model-none/rollout");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_THAT(unknown->body, HasSubstr("controller_model_id: "));
  httplib::Result scenes =
      client.Get(absl::StrCat(rollout, "?scenes=many").c_str());
  ASSERT_TRUE(scenes);
  EXPECT_EQ(scenes->status, 400);
  EXPECT_THAT(scenes->body, HasSubstr("scenes: must be an integer"));
}

}  // namespace
}  // namespace roboemu::testing
