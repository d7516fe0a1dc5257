#include "nmpc_sim/solvers/malloc_tuning.h"

#include <malloc.h>

#include <mutex>

namespace nmpc {

void TuneMallocForRepeatedSolves() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_TOP_PAD, 16 << 20);
  });
}

}  // namespace nmpc
