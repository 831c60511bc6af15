#pragma once
// Heap accounting for "allocates nothing" tests. Include in exactly one file of a test
// executable: it defines malloc, calloc and realloc, which then count every heap allocation of
// the process — the executable's definitions interpose glibc's for the shared libraries too,
// and operator new and Eigen both allocate through malloc. Under AddressSanitizer, which owns
// malloc, counting is off (VSG_COUNT_MALLOC 0) and tests that need it skip.

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define VSG_COUNT_MALLOC 0
#else
#define VSG_COUNT_MALLOC 1
#endif

namespace vsg::testing {
inline std::atomic<long> g_malloc_calls{0};
/// Heap allocations of the process so far (0 forever when VSG_COUNT_MALLOC is 0).
inline long MallocCalls() { return g_malloc_calls.load(std::memory_order_relaxed); }
}  // namespace vsg::testing

#if VSG_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  vsg::testing::g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  vsg::testing::g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  vsg::testing::g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#endif
