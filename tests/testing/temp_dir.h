// A temporary directory removed, with its contents, on destruction, and
// whole-file reads and writes for the tests that fill it.
#ifndef ROBOEMU_TESTS_TESTING_TEMP_DIR_H_
#define ROBOEMU_TESTS_TESTING_TEMP_DIR_H_

#include <string>

#include "absl/strings/string_view.h"

namespace roboemu::testing {

// Not thread-safe; one per test.
class TempDir {
 public:
  // Creates a fresh directory under $TEST_TMPDIR, $TMPDIR or /tmp; aborts
  // the test binary if it cannot.
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // Returns path() + "/" + name.
  std::string File(absl::string_view name) const;

 private:
  std::string path_;
};

// The bytes of the file at `path`; empty when it cannot be read.
std::string ReadFile(const std::string& path);
// Writes `text` to `path`, replacing what was there.
void WriteFile(const std::string& path, absl::string_view text);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_TEMP_DIR_H_
