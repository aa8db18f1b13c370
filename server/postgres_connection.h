// One libpq connection and PostgreSQL's binary wire format, the layer below
// PostgresJobStore: typed parameters in, typed columns out, SQLSTATEs mapped
// to absl::Status codes.
#ifndef ROBOEMU_SERVER_POSTGRES_CONNECTION_H_
#define ROBOEMU_SERVER_POSTGRES_CONNECTION_H_

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "absl/types/span.h"

struct pg_conn;
struct pg_result;

namespace roboemu::server {

// Returns true if `url` is a PostgreSQL connection URI (postgresql:// or
// postgres://).
bool IsPostgresUrl(absl::string_view url);

// Returns `url` without its password (the user info's ":password" and any
// "password=" parameter), fit for messages and logs.
std::string RedactPostgresUrl(absl::string_view url);

// The parameters of one statement, each sent in binary with its type, so
// no value is ever spliced into SQL text.
class PgParams {
 public:
  PgParams& Int32(int32_t value);
  PgParams& Int64(int64_t value);
  PgParams& Double(double value);
  PgParams& Bool(bool value);
  // `text` columns: UTF-8 without NUL bytes.
  PgParams& Text(absl::string_view value);
  // `bytea` columns: any bytes.
  PgParams& Bytes(absl::string_view value);
  // `timestamptz`, microseconds; InfinitePast/InfiniteFuture are
  // '-infinity'/'infinity'.
  PgParams& Time(absl::Time value);
  // One-dimensional arrays (for unnest()).
  PgParams& Int64Array(absl::Span<const int64_t> values);
  PgParams& DoubleArray(absl::Span<const double> values);
  PgParams& BoolArray(const std::vector<bool>& values);
  PgParams& TextArray(absl::Span<const std::string> values);

  int size() const { return static_cast<int>(data_.size()); }
  const std::vector<unsigned>& types() const { return types_; }
  const std::vector<std::string>& data() const { return data_; }

 private:
  PgParams& Add(unsigned type, std::string bytes);
  // Element type, then the encoded elements, each with its length.
  PgParams& Array(unsigned array_type, unsigned element_type, int count,
                  const std::string& elements);

  std::vector<unsigned> types_;
  std::vector<std::string> data_;
};

// The rows of one statement, columns in binary. Accessors take the types
// the SQL selects; a mismatch is a programmer error (assert).
class PgResult {
 public:
  explicit PgResult(pg_result* result) : result_(result) {}
  ~PgResult();
  PgResult(PgResult&& other) noexcept;
  PgResult& operator=(PgResult&& other) noexcept;
  PgResult(const PgResult&) = delete;
  PgResult& operator=(const PgResult&) = delete;

  int rows() const;
  // Rows an INSERT, UPDATE or DELETE changed.
  int64_t affected() const;
  bool IsNull(int row, int column) const;
  int32_t Int32(int row, int column) const;
  int64_t Int64(int row, int column) const;
  double Double(int row, int column) const;
  bool Bool(int row, int column) const;
  // `text` or `bytea`.
  std::string Bytes(int row, int column) const;
  absl::Time Time(int row, int column) const;

 private:
  friend class PgConnection;
  const char* Value(int row, int column, int size) const;

  pg_result* result_;
};

// One session. Not thread-safe: PostgresJobStore lends each connection to
// one thread at a time.
class PgConnection {
 public:
  // Connects to `url` (libpq's connection URI); `name` (the URL without its
  // password) starts every error message. Unavailable if the server cannot
  // be reached or refuses the login.
  static absl::StatusOr<std::unique_ptr<PgConnection>> Connect(
      const std::string& url, std::string name, int connect_timeout_seconds);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Runs `sql` with `params`, prepared on this session on first use as
  // statement number `id` (callers give each SQL text its own id and always
  // the same parameter types). `what` names the operation in errors.
  absl::StatusOr<PgResult> Execute(int id, const char* sql,
                                   const PgParams& params,
                                   absl::string_view what);
  // Runs `sql`, which takes no parameters (schema scripts, BEGIN, COMMIT).
  absl::Status Exec(const char* sql, absl::string_view what);
  // Runs `body` between BEGIN and COMMIT, rolling back if it fails.
  template <typename Fn>
  absl::Status Transaction(Fn body);

  // LISTEN (or UNLISTEN) on `channel`, which libpq quotes.
  absl::Status Listen(absl::string_view channel, bool listen);
  // The session's socket, for poll(); -1 if none.
  int Socket() const;
  // Reads what the server sent and returns the channels notified since the
  // last call, in order; Unavailable if the connection broke.
  absl::StatusOr<std::vector<std::string>> ReadNotifications();
  // Opens the session anew (LISTENs are lost); true if it is up.
  bool Reconnect();

  // Returns an error naming the store: "store <name>: <message>".
  absl::Status Error(absl::StatusCode code, absl::string_view message) const;
  // What its errors start with: "store <name>".
  std::string label() const { return absl::StrCat("store ", name_); }

 private:
  PgConnection(pg_conn* conn, std::string name)
      : conn_(conn), name_(std::move(name)) {}
  // Reconnects a session the server dropped (statements are prepared anew),
  // except inside a transaction, whose earlier statements died with it.
  absl::Status EnsureConnected();
  // The status of a failed result (or of a lost connection when null).
  absl::Status ResultError(const pg_result* result,
                           absl::string_view what) const;

  pg_conn* const conn_;
  const std::string name_;
  std::vector<bool> prepared_;
  bool in_transaction_ = false;
};

template <typename Fn>
absl::Status PgConnection::Transaction(Fn body) {
  absl::Status status = Exec("BEGIN", "begin");
  if (!status.ok()) return status;
  in_transaction_ = true;
  status = body();
  if (status.ok()) status = Exec("COMMIT", "commit");
  if (!status.ok()) Exec("ROLLBACK", "rollback").IgnoreError();
  in_transaction_ = false;
  return status;
}

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_POSTGRES_CONNECTION_H_
