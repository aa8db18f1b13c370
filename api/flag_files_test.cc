#include "api/flag_files.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::api {
namespace {

using ::testing::HasSubstr;

// A path of its own under the test's scratch directory.
std::string ScratchPath(absl::string_view name) {
  const char* base = std::getenv("TEST_TMPDIR");
  return absl::StrCat(base != nullptr ? base : "/tmp", "/flag_files_", getpid(),
                      "_", name);
}

TEST(ReadFlagFileTest, ReturnsTheFileBytes) {
  const std::string path = ScratchPath("ca.pem");
  std::ofstream(path, std::ios::binary) << std::string("a\0b\n", 4);
  absl::StatusOr<std::string> bytes = ReadFlagFile("--tls-ca", path);
  std::remove(path.c_str());
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(*bytes, std::string("a\0b\n", 4));
}

TEST(ReadFlagFileTest, AMissingFileNamesTheFlagAndThePath) {
  const std::string path = ScratchPath("missing.pem");
  absl::StatusOr<std::string> bytes = ReadFlagFile("--tls-ca", path);
  EXPECT_EQ(bytes.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bytes.status().message(),
              HasSubstr(absl::StrCat("--tls-ca: cannot read ", path)));
}

TEST(ReadFlagFileTest, ADirectoryIsNotAFile) {
  EXPECT_EQ(ReadFlagFile("--token-file", "/").status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace roboemu::api
