// A fixture that gives each test this build's roboemu-server on a fresh
// SQLite store in a scratch directory. Header-only: ROBOEMU_SERVER_BINARY
// comes from the including test (roboemu_add_test ... RUNS_BINARIES).
#ifndef ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_
#define ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_

#include <memory>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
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

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
  std::string address_;  // the server's 127.0.0.1:PORT
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_REAL_SERVER_TEST_H_
