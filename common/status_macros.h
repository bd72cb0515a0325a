// RETURN_IF_ERROR / ASSIGN_OR_RETURN: Debian's abseil (20220623) ships no status macros, so the
// project defines them once, here.
#ifndef GYMRPC_COMMON_STATUS_MACROS_H_
#define GYMRPC_COMMON_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define GYMRPC_STATUS_CONCAT_INNER_(a, b) a##b
#define GYMRPC_STATUS_CONCAT_(a, b) GYMRPC_STATUS_CONCAT_INNER_(a, b)

// Returns from the enclosing function when `expr` (an absl::Status) is not OK.
#define RETURN_IF_ERROR(expr)                        \
  do {                                               \
    ::absl::Status gymrpc_status_ = (expr);          \
    if (!gymrpc_status_.ok()) return gymrpc_status_; \
  } while (false)

// `ASSIGN_OR_RETURN(lhs, expr)` evaluates the absl::StatusOr `expr`; on error it returns the
// status, otherwise it moves the value into `lhs` (which may be a declaration).
#define ASSIGN_OR_RETURN(lhs, expr) \
  GYMRPC_ASSIGN_OR_RETURN_IMPL_(GYMRPC_STATUS_CONCAT_(gymrpc_statusor_, __LINE__), lhs, expr)

#define GYMRPC_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                                  \
  if (!statusor.ok()) return std::move(statusor).status(); \
  lhs = std::move(statusor).value()

#endif  // GYMRPC_COMMON_STATUS_MACROS_H_
