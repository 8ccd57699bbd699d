#include "lpv/core/build_info.h"

#include <unistd.h>

#ifndef LPV_INSTRUCTION_SET
#define LPV_INSTRUCTION_SET "baseline"
#endif

namespace lpv {

const char* InstructionSet() noexcept { return LPV_INSTRUCTION_SET; }

}  // namespace lpv

// Referenced by the link options of a static liblpv built for x86-64-v3
// (lpv/CMakeLists.txt: --undefined), so that the archive member holding the
// check below is linked into every program, not only into those that call
// InstructionSet().
extern "C" void lpv_instruction_set_guard() noexcept {}

#if defined(LPV_REQUIRE_X86_64_V3) && defined(__x86_64__)
namespace {

// Runs when liblpv is loaded, before its other initialisers (priority 101),
// and is compiled for plain x86-64 so that it can run on any CPU: the rest of
// the library may execute AVX2 or FMA instructions anywhere. It ends the
// process (status 70), also one that loads liblpv with dlopen: no code of the
// library may run there.
__attribute__((constructor(101), target("arch=x86-64"))) void RequireX8664V3() {
  __builtin_cpu_init();
#if !defined(__clang__) && __GNUC__ >= 12
  const bool ok = __builtin_cpu_supports("x86-64-v3");
#else
  // The list of cmake/cpu_probe.cc, so that the library refuses exactly the
  // CPUs on which the configure-time probe would have chosen the baseline.
  const bool ok = __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
                  __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
#endif
  if (ok) return;
  static const char kMessage[] =
      "liblpv was built for x86-64-v3 (AVX2, FMA) and this CPU lacks it: rebuild lpv on this "
      "machine, or configure with -DLPV_ARCH=baseline\n";
  const ssize_t written = write(2, kMessage, sizeof kMessage - 1);
  (void)written;
  _exit(70);
}

}  // namespace
#endif
