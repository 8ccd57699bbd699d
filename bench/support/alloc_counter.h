// Allocation counting for the benchmark programs: a thin view of the
// project's single malloc counter (tests/support/malloc_counter.h), which
// interposes malloc, calloc, realloc and the aligned allocators of the
// program and therefore also sees operator new (libstdc++ calls malloc),
// Eigen and SUNDIALS. Used to show that real-time steps allocate nothing.
#ifndef LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_
#define LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_

#include <cstdint>

namespace lpv::bench {

/// Number of C-allocator allocation calls (malloc, calloc, realloc, aligned
/// variants) in the process since program start; 0 when counting is disabled.
std::uint64_t AllocationCount();

/// False in the sanitizer build (LPV_SANITIZE), where ASan owns malloc and
/// nothing is counted.
bool AllocationCountingEnabled();

}  // namespace lpv::bench

#endif  // LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_
