#pragma once

namespace lobatto::internal {

// Makes the C allocator keep freed memory for reuse instead of returning it to the kernel
// (glibc: no mmap'd blocks, a trim threshold of 1 GiB), once per process. MUMPS allocates and
// frees its factorisation workspace on every factorisation; with glibc's defaults each one gets
// fresh pages from the kernel, zeroed on first touch (docs/solvers.md, "The allocator").
// Skipped when the user has set the allocator's own tunables (GLIBC_TUNABLES with glibc.malloc,
// MALLOC_MMAP_MAX_, MALLOC_TRIM_THRESHOLD_) or LOBATTO_KEEP_MALLOC_DEFAULTS=1, and where the
// C library is not glibc. Returns whether the settings are in force.
bool keep_freed_memory_for_reuse();

}  // namespace lobatto::internal
