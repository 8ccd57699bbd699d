// Process-wide count of heap allocations made through the C allocator.
//
// malloc_counter.cc defines malloc, calloc, realloc, reallocarray,
// posix_memalign, aligned_alloc, memalign, valloc, pvalloc and free in the
// executable it is linked into; each forwards to glibc's own implementation
// (__libc_malloc, ...) after counting the call. Because the dynamic linker
// resolves every shared library's malloc to the executable's definition, the
// count includes allocations made by liblpv, Eigen, SUNDIALS and libstdc++'s
// operator new (which calls malloc). free is forwarded but not counted.
//
// Under the sanitizer build (compile definition LPV_SANITIZE) AddressSanitizer
// owns malloc, so the interposition is compiled out: MallocCountingEnabled()
// returns false and MallocCount() stays 0. Tests that rely on the count must
// then GTEST_SKIP().
#ifndef LPV_TESTS_SUPPORT_MALLOC_COUNTER_H_
#define LPV_TESTS_SUPPORT_MALLOC_COUNTER_H_

#include <cstdint>

namespace lpv::testing_support {

/// Number of allocation calls (malloc, calloc, realloc, reallocarray,
/// posix_memalign, aligned_alloc, memalign, valloc, pvalloc) made by any
/// thread of the process since it started; 0 when counting is disabled.
/// Does not itself allocate.
std::uint64_t MallocCount() noexcept;

/// True when the allocator is interposed and MallocCount() is meaningful
/// (false in the sanitizer build).
bool MallocCountingEnabled() noexcept;

}  // namespace lpv::testing_support

#endif  // LPV_TESTS_SUPPORT_MALLOC_COUNTER_H_
