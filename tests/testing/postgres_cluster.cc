#include "tests/testing/postgres_cluster.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pwd.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "server/postgres_connection.h"

namespace roboemu::testing {
namespace {

constexpr const char* kRunAs[] = {"/usr/sbin/runuser", "/sbin/runuser"};
// sockaddr_un's sun_path holds 108 bytes with the terminating NUL.
constexpr size_t kMaxSocketPath = 107;

// The last `bytes` of a file, for error messages.
std::string Tail(const std::string& path, size_t bytes = 1500) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  if (all.size() > bytes) all = "..." + all.substr(all.size() - bytes);
  return all;
}

absl::StatusOr<int> FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return absl::InternalError("socket() failed");
  sockaddr_in address = {};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  int port = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    port = ntohs(address.sin_port);
  }
  close(fd);
  if (port < 0) return absl::InternalError("no free loopback port");
  return port;
}

std::string RandomPassword() {
  std::random_device random;
  std::string password;
  for (int i = 0; i < 6; ++i) {
    absl::StrAppendFormat(&password, "%08x", random());
  }
  return password;
}

}  // namespace

PostgresCluster::PostgresCluster(Options options)
    : options_(std::move(options)) {}

PostgresCluster::~PostgresCluster() {
  // Also stops a server that came up after pg_ctl gave up waiting.
  if (access(dir_.File("data/postmaster.pid").c_str(), F_OK) != 0) return;
  absl::Status stopped =
      Run({absl::StrCat(options_.bin_dir, "/pg_ctl"), "-D", dir_.File("data"),
           "-m", "immediate", "-w", "stop"},
          dir_.File("pg_ctl.log"));
  if (!stopped.ok()) {
    std::fprintf(stderr, "PostgresCluster: %s\n",
                 std::string(stopped.message()).c_str());
  }
}

absl::Status PostgresCluster::Run(const std::vector<std::string>& argv,
                                  const std::string& log) const {
  std::vector<std::string> command;
  if (geteuid() == 0) {
    // PostgreSQL refuses to run as root.
    const char* run_as = nullptr;
    for (const char* candidate : kRunAs) {
      if (access(candidate, X_OK) == 0) run_as = candidate;
    }
    if (run_as == nullptr) {
      return absl::FailedPreconditionError(
          "runuser not found: cannot run PostgreSQL as a non-root user");
    }
    command = {run_as, "-u", options_.server_user, "--"};
  }
  command.insert(command.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (std::string& arg : command) args.push_back(arg.data());
  args.push_back(nullptr);

  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (log_fd < 0)
    return absl::InternalError(absl::StrCat("cannot write ", log));
  const pid_t pid = fork();
  if (pid == 0) {
    // The child only calls async-signal-safe functions before exec.
    if (chdir(dir_.path().c_str()) != 0) _exit(126);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  close(log_fd);
  if (pid < 0) return absl::InternalError("fork() failed");
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return absl::OkStatus();
  return absl::InternalError(
      absl::StrCat(argv[0], " failed (status ", status, "):\n", Tail(log)));
}

absl::Status PostgresCluster::GiveToServerUser(const std::string& path) const {
  if (geteuid() != 0) return absl::OkStatus();
  const passwd* user = getpwnam(options_.server_user.c_str());
  if (user == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "user ", options_.server_user,
        " does not exist: scripts/setup.sh installs postgresql, which "
        "creates it"));
  }
  if (chown(path.c_str(), user->pw_uid, user->pw_gid) != 0) {
    return absl::InternalError(absl::StrCat("cannot chown ", path));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> PostgresCluster::Template() const {
  const std::string initdb = absl::StrCat(options_.bin_dir, "/initdb");
  if (access(initdb.c_str(), X_OK) != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("PostgreSQL is not installed (no ", initdb,
                     "): scripts/setup.sh installs postgresql"));
  }
  const std::string path = absl::StrCat(
      std::filesystem::path(dir_.path()).parent_path().string(),
      "/postgres_template_", absl::Hex(std::hash<std::string>()(initdb)));
  const std::string version_file = path + "/data/PG_VERSION";
  if (access(version_file.c_str(), F_OK) == 0) return path;

  std::vector<char> pattern(path.begin(), path.end());
  const std::string suffix = ".tmp_XXXXXX";
  pattern.insert(pattern.end(), suffix.begin(), suffix.end());
  pattern.push_back('\0');
  if (mkdtemp(pattern.data()) == nullptr) {
    return absl::InternalError(absl::StrCat("cannot create ", path));
  }
  const std::string building = pattern.data();
  auto build = [&]() -> absl::Status {
    RETURN_IF_ERROR(GiveToServerUser(building));
    const std::string password_file = building + "/password";
    {
      std::ofstream out(password_file);
      out << RandomPassword() << "\n";
      if (!out) return absl::InternalError("cannot write the password file");
    }
    RETURN_IF_ERROR(GiveToServerUser(password_file));
    RETURN_IF_ERROR(Run({initdb, "-D", building + "/data", "-U", "postgres",
                         "--auth-local=trust", "--auth-host=scram-sha-256",
                         absl::StrCat("--pwfile=", password_file),
                         "--encoding=UTF8", "--locale=C", "--no-sync"},
                        dir_.File("initdb.log")));
    // A test cluster: speed over durability, loopback only.
    std::ofstream conf(building + "/data/postgresql.conf", std::ios::app);
    conf << "listen_addresses = '127.0.0.1'\n"
         << "fsync = off\nsynchronous_commit = off\nfull_page_writes = off\n";
    if (!conf) return absl::InternalError("cannot write postgresql.conf");
    return absl::OkStatus();
  };
  absl::Status built = build();
  // Another test process may have finished its template first: keep that.
  if (!built.ok() || rename(building.c_str(), path.c_str()) != 0) {
    std::error_code ignored;
    std::filesystem::remove_all(building, ignored);
  }
  RETURN_IF_ERROR(built);
  if (access(version_file.c_str(), F_OK) != 0) {
    return absl::InternalError(absl::StrCat("cannot create ", path));
  }
  return path;
}

absl::Status PostgresCluster::CopyTemplate(const std::string& path) {
  std::ifstream password(path + "/password");
  std::getline(password, password_);
  if (password_.empty()) {
    return absl::InternalError(absl::StrCat("no password in ", path));
  }
  RETURN_IF_ERROR(GiveToServerUser(dir_.path()));
  RETURN_IF_ERROR(Run({"/bin/cp", "-a", path + "/data", dir_.File("data")},
                      dir_.File("cp.log")));
  // Its own socket directory (none if the path is too long for a socket),
  // so that clusters never share one.
  const std::string socket_dir =
      dir_.path().size() + sizeof("/.s.PGSQL.65535") - 1 <= kMaxSocketPath
          ? dir_.path()
          : "";
  std::ofstream conf(dir_.File("data/postgresql.conf"), std::ios::app);
  conf << "unix_socket_directories = '" << socket_dir << "'\n";
  if (!conf) return absl::InternalError("cannot write postgresql.conf");
  return absl::OkStatus();
}

absl::Status PostgresCluster::StartServer() {
  return Run({absl::StrCat(options_.bin_dir, "/pg_ctl"), "-D",
              dir_.File("data"), "-l", dir_.File("server.log"), "-o",
              absl::StrCat("-p ", port_), "-w", "-t", "60", "start"},
             dir_.File("pg_ctl.log"));
}

absl::StatusOr<std::string> PostgresCluster::Start() {
  ASSIGN_OR_RETURN(const std::string path, Template());
  RETURN_IF_ERROR(CopyTemplate(path));
  // Another process may take the port between the probe and the start.
  absl::Status started;
  for (int attempt = 0; attempt < 3; ++attempt) {
    ASSIGN_OR_RETURN(port_, FreeLoopbackPort());
    started = StartServer();
    if (started.ok()) break;
  }
  if (!started.ok()) {
    return absl::InternalError(absl::StrCat(
        started.message(), "\nserver log:\n", Tail(dir_.File("server.log"))));
  }
  return Url("postgres", password_);
}

absl::StatusOr<std::string> PostgresCluster::CreateDatabase(
    absl::string_view prefix) {
  for (char c : prefix) {
    if (!absl::ascii_islower(c) && !absl::ascii_isdigit(c) && c != '_') {
      return absl::InvalidArgumentError(absl::StrCat(
          "prefix: must be lower-case letters, digits and _, got ", prefix));
    }
  }
  const std::string name = absl::StrCat(prefix, "_", ++databases_);
  ASSIGN_OR_RETURN(std::unique_ptr<server::PgConnection> connection,
                   server::PgConnection::Connect(Url("postgres", password_),
                                                 "test cluster", 10));
  // The name is checked above: an identifier needs no quoting.
  RETURN_IF_ERROR(connection->Exec(
      absl::StrCat("CREATE DATABASE ", name).c_str(), "creating a database"));
  return Url(name, password_);
}

std::string PostgresCluster::Url(absl::string_view database,
                                 absl::string_view password) const {
  return absl::StrCat("postgresql://postgres:", password, "@127.0.0.1:", port_,
                      "/", database);
}

absl::StatusOr<std::string> CreateTestDatabase(
    std::unique_ptr<PostgresCluster>* cluster, absl::string_view prefix) {
  if (*cluster == nullptr) {
    auto started = std::make_unique<PostgresCluster>();
    RETURN_IF_ERROR(started->Start().status());
    *cluster = std::move(started);
  }
  return (*cluster)->CreateDatabase(prefix);
}

}  // namespace roboemu::testing
