// Configure-time probe (cmake/lpv_arch.cmake): prints "x86-64-v3" when the
// machine running it has every feature of that level that the compiler's
// -march=x86-64-v3 may use. Compiled for the compiler's default target.
#include <cstdio>

int main() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
#if !defined(__clang__) && __GNUC__ >= 12
  const bool v3 = __builtin_cpu_supports("x86-64-v3");
#else
  // Feature names every GCC and Clang knows; a CPU with AVX2, FMA and BMI2
  // (Haswell, Zen and later) has the rest of the level (F16C, MOVBE, LZCNT).
  // lpv/core/build_info.cc's load-time check uses the same list.
  const bool v3 = __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
                  __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
#endif
  std::puts(v3 ? "x86-64-v3" : "baseline");
#else
  std::puts("baseline");
#endif
  return 0;
}
