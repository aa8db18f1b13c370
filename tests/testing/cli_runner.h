// Runs the `roboemu` binary of this build (or any program) as a child
// process for tests: no shell, stdin from a string, extra environment
// variables, a timeout, and stdout / stderr captured.
#ifndef ROBOEMU_TESTS_TESTING_CLI_RUNNER_H_
#define ROBOEMU_TESTS_TESTING_CLI_RUNNER_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace roboemu::testing {

struct CliOptions {
  // Variables set (or replaced) in the child's environment, which is
  // otherwise this process's.
  std::vector<std::pair<std::string, std::string>> env;
  // The child's stdin (empty: an empty stdin).
  std::string stdin_text;
  // The child is killed (SIGKILL) if it runs longer.
  absl::Duration timeout = absl::Seconds(120);
  // >= 0: RLIMIT_FSIZE of the child (writes beyond it fail with EFBIG, as
  // on a full disk; SIGXFSZ is ignored so they fail rather than kill).
  int64_t max_file_bytes = -1;
};

// What a child process did.
struct CliResult {
  bool exited = false;     // exited normally (not by a signal)
  int exit_code = -1;      // when exited
  int signal = 0;          // when killed by a signal
  bool timed_out = false;  // still running at the deadline (then killed)
  std::string out;         // everything written to stdout
  std::string err;         // everything written to stderr
  absl::Duration elapsed;

  // "exit 0 after 1.2s" (or the signal, or "timed out"), then both outputs;
  // for failure messages.
  std::string Describe() const;
};

// Runs argv[0] (a path; no shell, no PATH search) with `argv`.
CliResult RunProcess(const std::vector<std::string>& argv,
                     const CliOptions& options = {});

// Runs this build's `roboemu` with `args`.
CliResult RunCli(const std::vector<std::string>& args,
                 const CliOptions& options = {});

// Splits a command line at spaces ("jobs --limit 3"); for arguments
// without spaces or quotes.
std::vector<std::string> SplitArgs(absl::string_view command_line);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_CLI_RUNNER_H_
