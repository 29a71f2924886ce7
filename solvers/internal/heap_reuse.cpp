#include "solvers/internal/heap_reuse.h"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace lobatto::internal {

namespace {

bool user_chose_allocator_settings() {
  const char* keep = std::getenv("LOBATTO_KEEP_MALLOC_DEFAULTS");
  if (keep != nullptr && std::strcmp(keep, "0") != 0 && keep[0] != '\0') return true;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc") != nullptr) return true;
  return std::getenv("MALLOC_MMAP_MAX_") != nullptr || std::getenv("MALLOC_TRIM_THRESHOLD_") != nullptr ||
         std::getenv("MALLOC_MMAP_THRESHOLD_") != nullptr;
}

bool apply() {
#if defined(__GLIBC__)
  if (user_chose_allocator_settings()) return false;
  constexpr int kTrimThreshold = 1 << 30;
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
#else
  return false;
#endif
}

}  // namespace

bool keep_freed_memory_for_reuse() {
  static const bool in_force = apply();
  return in_force;
}

}  // namespace lobatto::internal
