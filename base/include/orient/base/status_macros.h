// Status helpers for code that returns absl::Status / absl::StatusOr.
// Abseil 20220623 (Debian bookworm) ships no such macros, so we keep our own,
// prefixed ORIENT_ so they never clash with another library's.
#ifndef ORIENT_BASE_STATUS_MACROS_H_
#define ORIENT_BASE_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define ORIENT_INTERNAL_CONCAT_(a, b) a##b
#define ORIENT_INTERNAL_CONCAT(a, b) ORIENT_INTERNAL_CONCAT_(a, b)

// Returns from the enclosing function if `expr` (an absl::Status) is not OK.
#define ORIENT_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    ::absl::Status orient_status_ = (expr);          \
    if (!orient_status_.ok()) return orient_status_; \
  } while (false)

// `lhs = *expr` when `expr` (an absl::StatusOr<T>) is OK; otherwise returns
// its status. `lhs` may declare a variable: ORIENT_ASSIGN_OR_RETURN(auto q, F());
#define ORIENT_ASSIGN_OR_RETURN(lhs, expr) \
  ORIENT_INTERNAL_ASSIGN_OR_RETURN(ORIENT_INTERNAL_CONCAT(orient_statusor_, __LINE__), lhs, expr)

#define ORIENT_INTERNAL_ASSIGN_OR_RETURN(statusor, lhs, expr) \
  auto statusor = (expr);                                     \
  if (!statusor.ok()) return std::move(statusor).status();    \
  lhs = *std::move(statusor)

#endif  // ORIENT_BASE_STATUS_MACROS_H_
