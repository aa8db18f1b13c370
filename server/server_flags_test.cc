#include "server/server_flags.h"

#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::server {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

class ServerFlagsTest : public ::testing::Test {
 protected:
  ServerFlagsTest() { AddServerFlags(&app_, &flags_); }

  // Parses argv `args` (without the program name); EXPECTs success.
  void Parse(std::vector<std::string> args) {
    args.insert(args.begin(), "roboemu-server");
    EXPECT_EQ(ParseServerFlags(&app_, args, log_), std::nullopt);
  }

  CLI::App app_{"test"};
  ServerFlags flags_;
  std::ostringstream log_;
};

TEST_F(ServerFlagsTest, DashedSpellingsSetEveryOptionSilently) {
  Parse({"--max-running-jobs=3", "--max-queued-jobs", "5", "--port-file=p",
         "--shutdown-seconds=2.5", "--tls-cert=c", "--tls-key=k",
         "--token-file=t", "--max-receive-message-bytes=1000",
         "--max-hidden-units=7", "--max-patterns-per-set=8",
         "--max-stored-jobs=9", "--max-curve-points-per-job=10",
         "--max-query-rows=11", "--listen=127.0.0.1:0", "--db=x.db",
         "--threads=2"});
  EXPECT_EQ(log_.str(), "");
  const Server::Options& o = flags_.options;
  EXPECT_EQ(o.manager.max_running_jobs, 3);
  EXPECT_EQ(o.manager.max_queued_jobs, 5);
  EXPECT_EQ(flags_.port_file, "p");
  EXPECT_EQ(flags_.shutdown_seconds, 2.5);
  EXPECT_EQ(o.security.tls_cert_path, "c");
  EXPECT_EQ(o.security.tls_key_path, "k");
  EXPECT_EQ(flags_.token_file, "t");
  EXPECT_EQ(o.max_receive_message_bytes, 1000);
  EXPECT_EQ(o.manager.max_hidden_units, 7);
  EXPECT_EQ(o.manager.max_patterns_per_set, 8);
  EXPECT_EQ(o.manager.max_stored_jobs, 9);
  EXPECT_EQ(o.manager.max_curve_points_per_job, 10);
  EXPECT_EQ(o.max_query_rows, 11);
  EXPECT_EQ(o.listen_address, "127.0.0.1:0");
  EXPECT_EQ(o.store_path, "x.db");
  EXPECT_EQ(o.pool_threads, 2);
}

TEST_F(ServerFlagsTest, UnderscoreSpellingsStillWorkAndEachUseLogsOneLine) {
  Parse({"--max_running_jobs=3", "--port_file", "p", "--max_queued_jobs=4",
         "--tls_cert=c", "--tls_key=k"});
  EXPECT_EQ(flags_.options.manager.max_running_jobs, 3);
  EXPECT_EQ(flags_.options.manager.max_queued_jobs, 4);
  EXPECT_EQ(flags_.port_file, "p");
  EXPECT_EQ(flags_.options.security.tls_cert_path, "c");
  EXPECT_EQ(flags_.options.security.tls_key_path, "k");
  EXPECT_EQ(log_.str(),
            "roboemu-server: --max_running_jobs is deprecated, use "
            "--max-running-jobs\n"
            "roboemu-server: --port_file is deprecated, use --port-file\n"
            "roboemu-server: --max_queued_jobs is deprecated, use "
            "--max-queued-jobs\n"
            "roboemu-server: --tls_cert is deprecated, use --tls-cert\n"
            "roboemu-server: --tls_key is deprecated, use --tls-key\n");
}

TEST_F(ServerFlagsTest, RenamesOnlyFlagsThatExistAndStopsAtDoubleDash) {
  std::ostringstream log;
  EXPECT_THAT(RenameDeprecatedFlags(app_,
                                    {"roboemu-server", "--no_such_flag=1",
                                     "--db", "--tls_cert", "--", "--tls_key"},
                                    log),
              ElementsAre("roboemu-server", "--no_such_flag=1", "--db",
                          "--tls-cert", "--", "--tls_key"));
  EXPECT_EQ(log.str(),
            "roboemu-server: --tls_cert is deprecated, use --tls-cert\n");
}

TEST_F(ServerFlagsTest, UnknownFlagIsAUsageError) {
  std::ostringstream log;
  std::optional<int> exit_code =
      ParseServerFlags(&app_, {"roboemu-server", "--no_such_flag=1"}, log);
  ASSERT_TRUE(exit_code.has_value());
  EXPECT_NE(*exit_code, 0);
  EXPECT_THAT(log.str(), ::testing::IsEmpty());
}

TEST_F(ServerFlagsTest, DefaultsAreTheServersWithThePoolOnEveryThread) {
  Parse({});
  EXPECT_GE(flags_.options.pool_threads, 1);
  EXPECT_EQ(flags_.options.manager.max_running_jobs,
            JobManager::Options().max_running_jobs);
  EXPECT_EQ(flags_.shutdown_seconds, 10.0);
  EXPECT_THAT(app_.help(), HasSubstr("--max-running-jobs"));
}

TEST_F(ServerFlagsTest, TrainingRunsInTheBackgroundByDefault) {
  Parse({});
  EXPECT_TRUE(flags_.options.training_background);
}

TEST_F(ServerFlagsTest, TrainingNiceFalseKeepsTrainingAtNormalPriority) {
  Parse({"--training-nice=false"});
  EXPECT_FALSE(flags_.options.training_background);
}

TEST_F(ServerFlagsTest, QueueFlagsSetTheReplicaAndItsTimingsInSeconds) {
  Parse({"--replica-id=pod-7", "--lease-seconds=4.5", "--heartbeat-seconds=0.5",
         "--queue-poll-seconds=0.25"});
  const JobManager::Options& manager = flags_.options.manager;
  EXPECT_EQ(manager.replica_id, "pod-7");
  EXPECT_EQ(manager.lease, absl::Milliseconds(4500));
  EXPECT_EQ(manager.heartbeat, absl::Milliseconds(500));
  EXPECT_EQ(manager.queue_poll, absl::Milliseconds(250));
  // Unset, they keep the manager's defaults.
  CLI::App app{"defaults"};
  ServerFlags defaults;
  AddServerFlags(&app, &defaults);
  EXPECT_EQ(ParseServerFlags(&app, {"roboemu-server"}, log_), std::nullopt);
  EXPECT_EQ(defaults.options.manager.lease, JobManager::Options().lease);
  EXPECT_EQ(defaults.options.manager.replica_id, "");
  EXPECT_THAT(app.help(), HasSubstr("--lease-seconds"));
}

}  // namespace
}  // namespace roboemu::server
