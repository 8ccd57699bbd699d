#include "bench/support/alloc_counter.h"

#include "tests/support/malloc_counter.h"

namespace lpv::bench {

std::uint64_t AllocationCount() { return testing_support::MallocCount(); }

bool AllocationCountingEnabled() { return testing_support::MallocCountingEnabled(); }

}  // namespace lpv::bench
