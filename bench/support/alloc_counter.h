// Counts heap allocations made through global operator new in a benchmark
// program (the counter replaces the global operator new/delete of the binary
// it is linked into). Used to show that real-time steps allocate nothing.
#ifndef LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_
#define LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_

#include <cstdint>

namespace lpv::bench {

/// Number of successful global operator new calls since program start.
std::uint64_t AllocationCount();

}  // namespace lpv::bench

#endif  // LPV_BENCH_SUPPORT_ALLOC_COUNTER_H_
