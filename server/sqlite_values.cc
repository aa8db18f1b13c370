#include "server/sqlite_values.h"

#include <sqlite3.h>

#include <limits>

namespace roboemu::server::sqlite {

int64_t ToMicros(absl::Time t) {
  if (t == absl::InfinitePast()) return std::numeric_limits<int64_t>::min();
  if (t == absl::InfiniteFuture()) return std::numeric_limits<int64_t>::max();
  return absl::ToUnixMicros(t);
}
absl::Time FromMicros(int64_t us) {
  if (us == std::numeric_limits<int64_t>::min()) return absl::InfinitePast();
  if (us == std::numeric_limits<int64_t>::max()) return absl::InfiniteFuture();
  return absl::FromUnixMicros(us);
}

void BindText(sqlite3_stmt* stmt, int index, absl::string_view text) {
  sqlite3_bind_text(stmt, index, text.data(), static_cast<int>(text.size()),
                    SQLITE_TRANSIENT);
}
void BindBlob(sqlite3_stmt* stmt, int index, absl::string_view blob) {
  sqlite3_bind_blob(stmt, index, blob.data(), static_cast<int>(blob.size()),
                    SQLITE_TRANSIENT);
}
void BindDouble(sqlite3_stmt* stmt, int index, double value) {
  if (value != value) {
    sqlite3_bind_null(stmt, index);
  } else {
    sqlite3_bind_double(stmt, index, value);
  }
}
std::string ColumnText(sqlite3_stmt* stmt, int column) {
  const void* data = sqlite3_column_blob(stmt, column);
  const int size = sqlite3_column_bytes(stmt, column);
  if (data == nullptr) return "";
  return std::string(static_cast<const char*>(data), size);
}
double ColumnDouble(sqlite3_stmt* stmt, int column) {
  if (sqlite3_column_type(stmt, column) == SQLITE_NULL) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return sqlite3_column_double(stmt, column);
}
absl::Time ColumnTime(sqlite3_stmt* stmt, int column) {
  if (sqlite3_column_type(stmt, column) == SQLITE_NULL) {
    return absl::InfinitePast();
  }
  return FromMicros(sqlite3_column_int64(stmt, column));
}

StmtReset::~StmtReset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

}  // namespace roboemu::server::sqlite
