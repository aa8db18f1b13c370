// RETURN_IF_ERROR and ASSIGN_OR_RETURN: Abseil 20220623 ships neither.
#ifndef ROBOEMU_CORE_BASE_STATUS_MACROS_H_
#define ROBOEMU_CORE_BASE_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define ROBOEMU_STATUS_CONCAT_INNER_(a, b) a##b
#define ROBOEMU_STATUS_CONCAT_(a, b) ROBOEMU_STATUS_CONCAT_INNER_(a, b)

// Evaluates `expr` (an absl::Status) and returns it from the caller if not OK.
#define RETURN_IF_ERROR(expr)                          \
  do {                                                 \
    ::absl::Status roboemu_status_ = (expr);           \
    if (!roboemu_status_.ok()) return roboemu_status_; \
  } while (false)

// Evaluates `rexpr` (an absl::StatusOr<T>); on error returns its status,
// otherwise move-assigns the value to `lhs` (which may be a declaration).
#define ASSIGN_OR_RETURN(lhs, rexpr) \
  ROBOEMU_ASSIGN_OR_RETURN_IMPL_(    \
      ROBOEMU_STATUS_CONCAT_(roboemu_statusor_, __LINE__), lhs, rexpr)
#define ROBOEMU_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                   \
  if (!statusor.ok()) return std::move(statusor).status();   \
  lhs = std::move(statusor).value()

#endif  // ROBOEMU_CORE_BASE_STATUS_MACROS_H_
