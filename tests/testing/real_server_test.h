// A fixture that gives each test this build's roboemu-server on a fresh
// SQLite store in a scratch directory, and runs this build's roboemu
// against it. Header-only: ROBOEMU_SERVER_BINARY comes from the including
// test (roboemu_add_test ... RUNS_BINARIES).
#ifndef ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_
#define ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "roboemu/v1/trainer.pb.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::testing {

class RealServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto server = ServerProcess::Start(ROBOEMU_SERVER_BINARY,
                                       dir_.File("store.db"), dir_.path(), {});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    address_ = absl::StrCat("127.0.0.1:", server_->port());
  }

  // Runs `roboemu args` (with --server appended when `with_server`), stdin
  // `input`.
  CliResult Run(const std::string& args, bool with_server = true,
                const std::string& input = "") {
    std::vector<std::string> argv = SplitArgs(args);
    if (with_server) argv.insert(argv.end(), {"--server", address_});
    CliOptions options;
    options.stdin_text = input;
    return RunCli(argv, options);
  }

  // Runs `roboemu args` (see Run); expects exit `code` and a stderr that
  // matches `err`.
  void ExpectFailure(const std::string& args, int code,
                     const ::testing::Matcher<const std::string&>& err,
                     bool with_server = true) {
    const CliResult r = Run(args, with_server);
    EXPECT_EQ(r.exit_code, code) << args;
    EXPECT_THAT(r.err, err) << args;
  }

  // Runs `roboemu args` against the server (a `--wait --json` command),
  // asserts exit 0 and parses the job it printed into *job.
  void RunJob(const std::string& args, v1::Job* job) {
    const CliResult r = Run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto status = google::protobuf::util::JsonStringToMessage(r.out, job);
    ASSERT_TRUE(status.ok()) << status << " in " << r.out;
  }

  // Trains a tiny en1v4 job (3-8-34, 30 cycles); returns it as reported by
  // `train --wait --json`.
  v1::Job TrainTiny() {
    v1::Job job;
    RunJob(
        "train --preset en1v4 --hidden 8 --patterns 80 --test-patterns 40 "
        "--max-cycles 30 --seed 7 --wait --json",
        &job);
    return job;
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
  std::string address_;  // the server's 127.0.0.1:PORT
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_
