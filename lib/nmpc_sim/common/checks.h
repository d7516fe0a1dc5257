#pragma once
// Two tiers of checks (as Drake's DRAKE_THROW_UNLESS / DRAKE_DEMAND):
//
//  * NMPC_THROW_UNLESS(condition, message): a caller's error (a size that
//    does not match, an option out of range) -> std::invalid_argument with
//    the message; for library entry points that take user data.
//  * NMPC_DEMAND(condition): an internal invariant (the library's own
//    bookkeeping, or sizes at an interface the library itself calls) ->
//    std::logic_error naming the condition, file and line.
//
// Both are checked in every build type (Release included): they guard
// cheap conditions at API boundaries, not inner loops, where a violation
// would otherwise read or write out of bounds silently.

#include <stdexcept>
#include <string>

namespace nmpc {
namespace internal {

[[noreturn]] inline void DemandFailed(const char* condition, const char* file, int line) {
  throw std::logic_error(std::string("internal invariant failed: ") + condition + " (" + file +
                         ":" + std::to_string(line) + ")");
}

}  // namespace internal
}  // namespace nmpc

#define NMPC_DEMAND(condition)                                                        \
  do {                                                                                \
    if (!(condition)) ::nmpc::internal::DemandFailed(#condition, __FILE__, __LINE__); \
  } while (0)

#define NMPC_THROW_UNLESS(condition, message)                            \
  do {                                                                   \
    if (!(condition)) throw std::invalid_argument(std::string(message)); \
  } while (0)
