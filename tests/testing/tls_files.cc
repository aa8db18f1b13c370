#include "tests/testing/tls_files.h"

#include <sys/wait.h>

#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace roboemu::testing {

absl::StatusOr<TlsFiles> MakeTlsFiles(const TempDir& dir) {
  TlsFiles files{dir.File("cert.pem"), dir.File("key.pem")};
  const std::string command = absl::StrCat(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=IP:127.0.0.1,DNS:localhost -keyout ",
      files.key, " -out ", files.cert, " 2>/dev/null");
  const int status = std::system(command.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return absl::InternalError(
        absl::StrCat("openssl could not make a certificate: ", command));
  }
  return files;
}

}  // namespace roboemu::testing
