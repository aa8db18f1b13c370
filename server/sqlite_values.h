// Values in and out of SQLite statements, as SqliteJobStore stores them:
// times as Unix microseconds (the int64 extremes for the infinities), NaN
// as NULL, text and blobs copied.
#ifndef ROBOEMU_SERVER_SQLITE_VALUES_H_
#define ROBOEMU_SERVER_SQLITE_VALUES_H_

#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"
#include "absl/time/time.h"

struct sqlite3_stmt;

namespace roboemu::server::sqlite {

// Unset times are InfinitePast; they sort below any set one.
int64_t ToMicros(absl::Time t);
absl::Time FromMicros(int64_t us);

void BindText(sqlite3_stmt* stmt, int index, absl::string_view text);
void BindBlob(sqlite3_stmt* stmt, int index, absl::string_view blob);
// NaN is stored as NULL (SQLite has no NaN).
void BindDouble(sqlite3_stmt* stmt, int index, double value);
// Text or blob; "" for NULL.
std::string ColumnText(sqlite3_stmt* stmt, int column);
// NaN for NULL.
double ColumnDouble(sqlite3_stmt* stmt, int column);
// InfinitePast for NULL.
absl::Time ColumnTime(sqlite3_stmt* stmt, int column);

// Resets a statement and clears its bindings when it goes out of scope.
class StmtReset {
 public:
  explicit StmtReset(sqlite3_stmt* stmt) : stmt_(stmt) {}
  ~StmtReset();
  StmtReset(const StmtReset&) = delete;
  StmtReset& operator=(const StmtReset&) = delete;

 private:
  sqlite3_stmt* const stmt_;
};

}  // namespace roboemu::server::sqlite

#endif  // ROBOEMU_SERVER_SQLITE_VALUES_H_
