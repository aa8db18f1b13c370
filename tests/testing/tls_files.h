// A throwaway TLS identity for tests: a self-signed certificate for
// 127.0.0.1 and localhost, made by openssl.
#ifndef ROBOEMU_TESTS_TESTING_TLS_FILES_H_
#define ROBOEMU_TESTS_TESTING_TLS_FILES_H_

#include <string>

#include "absl/status/statusor.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::testing {

struct TlsFiles {
  std::string cert;  // PEM certificate, also the root a client trusts
  std::string key;   // PEM private key
};

// Writes cert.pem and key.pem into `dir` (valid for one day). Internal if
// openssl fails.
absl::StatusOr<TlsFiles> MakeTlsFiles(const TempDir& dir);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_TLS_FILES_H_
