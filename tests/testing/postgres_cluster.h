// A throwaway PostgreSQL cluster for tests: initdb in a temporary
// directory, a server on a free loopback port, one database per suite or
// test, everything gone when the object is.
#ifndef ROBOEMU_TESTS_TESTING_POSTGRES_CLUSTER_H_
#define ROBOEMU_TESTS_TESTING_POSTGRES_CLUSTER_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "tests/testing/temp_dir.h"

namespace roboemu::testing {

// Not thread-safe: start it and create databases from one thread (the
// URLs it returns may then be used from any). When the process runs as
// root, initdb and the server run as the unprivileged user `postgres`
// (PostgreSQL refuses to run as root), which owns the directory.
class PostgresCluster {
 public:
  struct Options {
    // Where initdb, pg_ctl and postgres live (Debian's postgresql-15).
    std::string bin_dir = "/usr/lib/postgresql/15/bin";
    // The user the server runs as when this process is root.
    std::string server_user = "postgres";
  };

  PostgresCluster() : PostgresCluster(Options()) {}
  explicit PostgresCluster(Options options);
  // Stops the server (pg_ctl stop -m immediate) and removes the directory.
  ~PostgresCluster();
  PostgresCluster(const PostgresCluster&) = delete;
  PostgresCluster& operator=(const PostgresCluster&) = delete;

  // Creates the cluster (superuser `postgres` with a random password over
  // TCP, fsync off; a copy of one initdb per build tree) and starts it on
  // 127.0.0.1 with its unix socket in the directory; returns the URL of the
  // `postgres` database. Call once. FailedPrecondition naming scripts/setup.sh
  // if PostgreSQL is not installed, Internal with the tail of the server log if
  // it won't start.
  absl::StatusOr<std::string> Start();

  // Creates a fresh, empty database and returns its URL (password
  // included). Names are "<prefix>_<n>"; the prefix is lower-case letters,
  // digits and underscores.
  absl::StatusOr<std::string> CreateDatabase(absl::string_view prefix = "test");

  // Returns the URL of `database` logging in with `password`.
  std::string Url(absl::string_view database, absl::string_view password) const;
  const std::string& password() const { return password_; }
  int port() const { return port_; }

 private:
  // Runs `argv` (argv[0] an absolute path) as the server user, output to
  // `log`; Internal with the log's tail if it fails.
  absl::Status Run(const std::vector<std::string>& argv,
                   const std::string& log) const;
  // Hands `path` to the server user when running as root.
  absl::Status GiveToServerUser(const std::string& path) const;
  // Returns the directory of an initdb output (data/ and the superuser's
  // password) that every cluster of this build tree copies: initdb takes
  // seconds, a copy a fraction of one. Made on first use.
  absl::StatusOr<std::string> Template() const;
  // Copies the template into the directory and takes its password.
  absl::Status CopyTemplate(const std::string& path);
  // Starts the server on port_.
  absl::Status StartServer();

  const Options options_;
  TempDir dir_;
  std::string password_;
  int port_ = 0;
  int databases_ = 0;
};

// For a suite sharing one cluster: starts `*cluster` (the fixture's
// static) on first use, then creates a fresh database; returns its URL.
absl::StatusOr<std::string> CreateTestDatabase(
    std::unique_ptr<PostgresCluster>* cluster,
    absl::string_view prefix = "test");

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_POSTGRES_CLUSTER_H_
