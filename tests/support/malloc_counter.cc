#include "tests/support/malloc_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#ifndef LPV_SANITIZE
#include <malloc.h>
#endif

namespace {

// Constant-initialised (no constructor runs), so allocations made before
// main() or during static initialisation are counted safely.
std::atomic<std::uint64_t> g_malloc_calls{0};

}  // namespace

namespace lpv::testing_support {

#ifdef LPV_SANITIZE

std::uint64_t MallocCount() noexcept { return 0; }
bool MallocCountingEnabled() noexcept { return false; }

#else

std::uint64_t MallocCount() noexcept { return g_malloc_calls.load(std::memory_order_relaxed); }
bool MallocCountingEnabled() noexcept { return true; }

#endif  // LPV_SANITIZE

}  // namespace lpv::testing_support

#ifndef LPV_SANITIZE

// glibc's allocator entry points, exported by libc.so.6 under these names so
// that a program replacing malloc can still reach the real implementation.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* pointer);
}

namespace {

inline void CountAllocation() noexcept { g_malloc_calls.fetch_add(1, std::memory_order_relaxed); }

inline bool IsPowerOfTwo(std::size_t value) noexcept {
  return value != 0 && (value & (value - 1)) == 0;
}

}  // namespace

// The replacements (noexcept like glibc's declarations). They must not
// allocate, throw or call anything that could re-enter them; the counter is a
// lock-free atomic.
extern "C" {

void* malloc(std::size_t size) noexcept {
  CountAllocation();
  return __libc_malloc(size);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  CountAllocation();
  return __libc_calloc(count, size);
}

void* realloc(void* pointer, std::size_t size) noexcept {
  CountAllocation();
  return __libc_realloc(pointer, size);
}

void* reallocarray(void* pointer, std::size_t count, std::size_t size) noexcept {
  CountAllocation();
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return __libc_realloc(pointer, bytes);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  CountAllocation();
  // POSIX: a power of two that is a multiple of sizeof(void*); *out is left
  // untouched on failure.
  if (!IsPowerOfTwo(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  CountAllocation();
  if (!IsPowerOfTwo(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, size);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  CountAllocation();
  return __libc_memalign(alignment, size);
}

void* valloc(std::size_t size) noexcept {
  CountAllocation();
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  CountAllocation();
  return __libc_pvalloc(size);
}

void free(void* pointer) noexcept { __libc_free(pointer); }

}  // extern "C"

#endif  // LPV_SANITIZE
