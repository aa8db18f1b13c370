#include "server/postgres_connection.h"

#include <libpq-fe.h>

#include <cassert>
#include <cstring>
#include <limits>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace roboemu::server {
namespace {

// Type OIDs of the built-in types (catalog/pg_type.dat; stable across
// releases).
constexpr unsigned kBoolOid = 16;
constexpr unsigned kByteaOid = 17;
constexpr unsigned kInt8Oid = 20;
constexpr unsigned kInt4Oid = 23;
constexpr unsigned kTextOid = 25;
constexpr unsigned kFloat8Oid = 701;
constexpr unsigned kTimestampTzOid = 1184;
constexpr unsigned kBoolArrayOid = 1000;
constexpr unsigned kTextArrayOid = 1009;
constexpr unsigned kInt8ArrayOid = 1016;
constexpr unsigned kFloat8ArrayOid = 1022;

// timestamptz counts microseconds from 2000-01-01 00:00 UTC; the extremes
// of int64 are its infinities.
constexpr int64_t kPostgresEpochUnixMicros = 946684800000000;

// The binary format is big-endian.
void PutBigEndian(uint64_t value, int bytes, std::string* out) {
  for (int i = bytes - 1; i >= 0; --i) {
    out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
  }
}
uint64_t GetBigEndian(const char* data, int bytes) {
  uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) {
    value = (value << 8) | static_cast<unsigned char>(data[i]);
  }
  return value;
}
std::string BigEndian(uint64_t value, int bytes) {
  std::string out;
  PutBigEndian(value, bytes, &out);
  return out;
}
uint64_t DoubleBits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// The message of a libpq error: its first line, without the trailing
// newline.
std::string FirstLine(const char* message) {
  if (message == nullptr) return "unknown error";
  absl::string_view text = message;
  text = text.substr(0, text.find('\n'));
  return std::string(absl::StripAsciiWhitespace(text));
}

absl::StatusCode CodeOfSqlState(absl::string_view state) {
  if (state == "23505") return absl::StatusCode::kAlreadyExists;
  if (state == "40001" || state == "40P01") return absl::StatusCode::kAborted;
  // Invalid UTF-8 or a NUL byte in a text value.
  if (state == "22021" || state == "22P05") {
    return absl::StatusCode::kInvalidArgument;
  }
  if (state == "XX001" || state == "XX002") return absl::StatusCode::kDataLoss;
  // Connection exceptions, too many connections, server shutting down.
  if (absl::StartsWith(state, "08") || absl::StartsWith(state, "53") ||
      absl::StartsWith(state, "57P")) {
    return absl::StatusCode::kUnavailable;
  }
  return absl::StatusCode::kInternal;
}

}  // namespace

bool IsPostgresUrl(absl::string_view url) {
  return absl::StartsWith(url, "postgresql://") ||
         absl::StartsWith(url, "postgres://");
}

std::string RedactPostgresUrl(absl::string_view url) {
  const size_t scheme_end = url.find("://");
  if (scheme_end == absl::string_view::npos) return std::string(url);
  const size_t authority = scheme_end + 3;
  std::string out(url.substr(0, authority));
  absl::string_view rest = url.substr(authority);
  const size_t query = rest.find('?');
  // The user info ends at the last '@' before the query, even where a
  // password holds an unescaped '/' (which libpq would reject).
  const size_t at = rest.substr(0, query).rfind('@');
  if (at != absl::string_view::npos) {
    const absl::string_view user = rest.substr(0, at);
    absl::StrAppend(&out, user.substr(0, user.find(':')));
    rest.remove_prefix(at);
  }
  absl::StrAppend(&out, rest.substr(0, rest.find('?')));
  if (query == absl::string_view::npos) return out;
  std::vector<absl::string_view> kept;
  for (absl::string_view param :
       absl::StrSplit(rest.substr(rest.find('?') + 1), '&')) {
    const absl::string_view key = param.substr(0, param.find('='));
    if (!absl::EqualsIgnoreCase(key, "password")) kept.push_back(param);
  }
  if (!kept.empty()) absl::StrAppend(&out, "?", absl::StrJoin(kept, "&"));
  return out;
}

PgParams& PgParams::Add(unsigned type, std::string bytes) {
  types_.push_back(type);
  data_.push_back(std::move(bytes));
  return *this;
}

PgParams& PgParams::Int32(int32_t value) {
  return Add(kInt4Oid, BigEndian(static_cast<uint32_t>(value), 4));
}
PgParams& PgParams::Int64(int64_t value) {
  return Add(kInt8Oid, BigEndian(static_cast<uint64_t>(value), 8));
}
PgParams& PgParams::Double(double value) {
  return Add(kFloat8Oid, BigEndian(DoubleBits(value), 8));
}
PgParams& PgParams::Bool(bool value) {
  return Add(kBoolOid, std::string(1, value ? '\1' : '\0'));
}
PgParams& PgParams::Text(absl::string_view value) {
  return Add(kTextOid, std::string(value));
}
PgParams& PgParams::Bytes(absl::string_view value) {
  return Add(kByteaOid, std::string(value));
}
PgParams& PgParams::Time(absl::Time value) {
  int64_t micros;
  if (value == absl::InfinitePast()) {
    micros = std::numeric_limits<int64_t>::min();
  } else if (value == absl::InfiniteFuture()) {
    micros = std::numeric_limits<int64_t>::max();
  } else {
    micros = absl::ToUnixMicros(value) - kPostgresEpochUnixMicros;
  }
  return Add(kTimestampTzOid, BigEndian(static_cast<uint64_t>(micros), 8));
}

PgParams& PgParams::Array(unsigned array_type, unsigned element_type, int count,
                          const std::string& elements) {
  // Header: dimensions, has-nulls flag, element type; then per dimension
  // its length and lower bound.
  std::string bytes;
  PutBigEndian(count > 0 ? 1 : 0, 4, &bytes);
  PutBigEndian(0, 4, &bytes);
  PutBigEndian(element_type, 4, &bytes);
  if (count > 0) {
    PutBigEndian(static_cast<uint32_t>(count), 4, &bytes);
    PutBigEndian(1, 4, &bytes);
  }
  bytes += elements;
  return Add(array_type, std::move(bytes));
}

PgParams& PgParams::Int64Array(absl::Span<const int64_t> values) {
  std::string elements;
  for (int64_t value : values) {
    PutBigEndian(8, 4, &elements);
    PutBigEndian(static_cast<uint64_t>(value), 8, &elements);
  }
  return Array(kInt8ArrayOid, kInt8Oid, static_cast<int>(values.size()),
               elements);
}
PgParams& PgParams::DoubleArray(absl::Span<const double> values) {
  std::string elements;
  for (double value : values) {
    PutBigEndian(8, 4, &elements);
    PutBigEndian(DoubleBits(value), 8, &elements);
  }
  return Array(kFloat8ArrayOid, kFloat8Oid, static_cast<int>(values.size()),
               elements);
}
PgParams& PgParams::BoolArray(const std::vector<bool>& values) {
  std::string elements;
  for (bool value : values) {
    PutBigEndian(1, 4, &elements);
    elements.push_back(value ? '\1' : '\0');
  }
  return Array(kBoolArrayOid, kBoolOid, static_cast<int>(values.size()),
               elements);
}

PgParams& PgParams::TextArray(absl::Span<const std::string> values) {
  std::string elements;
  for (const std::string& value : values) {
    PutBigEndian(value.size(), 4, &elements);
    elements += value;
  }
  return Array(kTextArrayOid, kTextOid, static_cast<int>(values.size()),
               elements);
}

PgResult::~PgResult() { PQclear(result_); }
PgResult::PgResult(PgResult&& other) noexcept
    : result_(std::exchange(other.result_, nullptr)) {}
PgResult& PgResult::operator=(PgResult&& other) noexcept {
  if (this != &other) {
    PQclear(result_);
    result_ = std::exchange(other.result_, nullptr);
  }
  return *this;
}

int PgResult::rows() const { return PQntuples(result_); }
int64_t PgResult::affected() const {
  int64_t count = 0;
  if (!absl::SimpleAtoi(PQcmdTuples(result_), &count)) return 0;
  return count;
}
bool PgResult::IsNull(int row, int column) const {
  return PQgetisnull(result_, row, column) != 0;
}
const char* PgResult::Value(int row, int column, int size) const {
  assert(PQgetlength(result_, row, column) == size);
  (void)size;
  return PQgetvalue(result_, row, column);
}
int32_t PgResult::Int32(int row, int column) const {
  return static_cast<int32_t>(GetBigEndian(Value(row, column, 4), 4));
}
int64_t PgResult::Int64(int row, int column) const {
  return static_cast<int64_t>(GetBigEndian(Value(row, column, 8), 8));
}
double PgResult::Double(int row, int column) const {
  const uint64_t bits = GetBigEndian(Value(row, column, 8), 8);
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}
bool PgResult::Bool(int row, int column) const {
  return *Value(row, column, 1) != 0;
}
std::string PgResult::Bytes(int row, int column) const {
  return std::string(PQgetvalue(result_, row, column),
                     PQgetlength(result_, row, column));
}
absl::Time PgResult::Time(int row, int column) const {
  const int64_t micros = Int64(row, column);
  if (micros == std::numeric_limits<int64_t>::min()) {
    return absl::InfinitePast();
  }
  if (micros == std::numeric_limits<int64_t>::max()) {
    return absl::InfiniteFuture();
  }
  return absl::FromUnixMicros(micros + kPostgresEpochUnixMicros);
}

absl::StatusOr<std::unique_ptr<PgConnection>> PgConnection::Connect(
    const std::string& url, std::string name, int connect_timeout_seconds) {
  // Keywords after "dbname" override what the URL says; those before it are
  // defaults the URL may override.
  const std::string timeout = absl::StrCat(connect_timeout_seconds);
  const char* keywords[] = {"connect_timeout", "application_name", "dbname",
                            "client_encoding", nullptr};
  const char* values[] = {timeout.c_str(), "roboemu-server", url.c_str(),
                          "UTF8", nullptr};
  pg_conn* conn = PQconnectdbParams(keywords, values, /*expand_dbname=*/1);
  if (conn == nullptr) {
    return absl::UnavailableError(
        absl::StrCat("store ", name, ": cannot connect: out of memory"));
  }
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string message = FirstLine(PQerrorMessage(conn));
    PQfinish(conn);
    return absl::UnavailableError(
        absl::StrCat("store ", name, ": cannot connect: ", message));
  }
  // "relation already exists, skipping" and the like are not errors.
  PQsetNoticeProcessor(
      conn, [](void*, const char*) {}, nullptr);
  return std::unique_ptr<PgConnection>(new PgConnection(conn, std::move(name)));
}

PgConnection::~PgConnection() { PQfinish(conn_); }

absl::Status PgConnection::Error(absl::StatusCode code,
                                 absl::string_view message) const {
  return absl::Status(code, absl::StrCat(label(), ": ", message));
}

absl::Status PgConnection::ResultError(const pg_result* result,
                                       absl::string_view what) const {
  if (PQstatus(conn_) != CONNECTION_OK) {
    return Error(absl::StatusCode::kUnavailable,
                 absl::StrCat(what, ": connection lost: ",
                              FirstLine(PQerrorMessage(conn_))));
  }
  const char* state = result == nullptr
                          ? nullptr
                          : PQresultErrorField(result, PG_DIAG_SQLSTATE);
  const std::string message = FirstLine(
      result == nullptr ? PQerrorMessage(conn_) : PQresultErrorMessage(result));
  return Error(
      state == nullptr ? absl::StatusCode::kInternal : CodeOfSqlState(state),
      absl::StrCat(what, ": ", message));
}

absl::Status PgConnection::EnsureConnected() {
  if (PQstatus(conn_) == CONNECTION_OK) return absl::OkStatus();
  if (in_transaction_) {
    return Error(absl::StatusCode::kUnavailable,
                 "connection lost during a transaction");
  }
  PQreset(conn_);
  prepared_.assign(prepared_.size(), false);
  if (PQstatus(conn_) == CONNECTION_OK) return absl::OkStatus();
  return Error(
      absl::StatusCode::kUnavailable,
      absl::StrCat("cannot reconnect: ", FirstLine(PQerrorMessage(conn_))));
}

absl::StatusOr<PgResult> PgConnection::Execute(int id, const char* sql,
                                               const PgParams& params,
                                               absl::string_view what) {
  absl::Status connected = EnsureConnected();
  if (!connected.ok()) return connected;
  if (static_cast<int>(prepared_.size()) <= id) prepared_.resize(id + 1);
  const std::string name = absl::StrCat("s", id);
  if (!prepared_[id]) {
    PgResult prepared(PQprepare(conn_, name.c_str(), sql, params.size(),
                                params.types().data()));
    if (PQresultStatus(prepared.result_) != PGRES_COMMAND_OK) {
      return ResultError(prepared.result_, absl::StrCat(what, " (prepare)"));
    }
    prepared_[id] = true;
  }
  std::vector<const char*> values;
  std::vector<int> lengths;
  for (const std::string& value : params.data()) {
    values.push_back(value.data());
    lengths.push_back(static_cast<int>(value.size()));
  }
  const std::vector<int> formats(params.size(), 1);
  PgResult result(PQexecPrepared(conn_, name.c_str(), params.size(),
                                 values.data(), lengths.data(), formats.data(),
                                 /*resultFormat=*/1));
  const ExecStatusType status = PQresultStatus(result.result_);
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
    return ResultError(result.result_, what);
  }
  return result;
}

absl::Status PgConnection::Exec(const char* sql, absl::string_view what) {
  absl::Status connected = EnsureConnected();
  if (!connected.ok()) return connected;
  PgResult result(PQexec(conn_, sql));
  const ExecStatusType status = PQresultStatus(result.result_);
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
    return ResultError(result.result_, what);
  }
  return absl::OkStatus();
}

absl::Status PgConnection::Listen(absl::string_view channel, bool listen) {
  // LISTEN takes no parameters: the channel is quoted by libpq instead.
  const std::string name(channel);
  char* quoted = PQescapeIdentifier(conn_, name.data(), name.size());
  if (quoted == nullptr) {
    return Error(absl::StatusCode::kInvalidArgument,
                 absl::StrCat("channel \"", channel,
                              "\": ", FirstLine(PQerrorMessage(conn_))));
  }
  const std::string command =
      absl::StrCat(listen ? "LISTEN " : "UNLISTEN ", quoted);
  PQfreemem(quoted);
  return Exec(command.c_str(), listen ? "listening" : "unlistening");
}

int PgConnection::Socket() const { return PQsocket(conn_); }

absl::StatusOr<std::vector<std::string>> PgConnection::ReadNotifications() {
  if (PQconsumeInput(conn_) == 0) {
    return Error(absl::StatusCode::kUnavailable,
                 absl::StrCat("reading notifications: ",
                              FirstLine(PQerrorMessage(conn_))));
  }
  std::vector<std::string> channels;
  while (PGnotify* notify = PQnotifies(conn_)) {
    channels.emplace_back(notify->relname);
    PQfreemem(notify);
  }
  return channels;
}

bool PgConnection::Reconnect() {
  PQreset(conn_);
  prepared_.assign(prepared_.size(), false);
  return PQstatus(conn_) == CONNECTION_OK;
}

}  // namespace roboemu::server
