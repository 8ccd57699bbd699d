# Instruction set of everything lpv compiles (library, CLI, tests, benchmarks).
#
# LPV_ARCH:
#   auto       (default) x86-64-v3 (AVX2, FMA, BMI2) when the compiler accepts
#              -march=x86-64-v3 and the machine that configures the build runs
#              it, baseline otherwise;
#   baseline   the compiler's default target (x86-64: SSE2);
#   x86-64-v3  -march=x86-64-v3 whatever the configuring machine;
#   native     -march=native (only for running on the build machine itself).
#
# Why: the Ipopt backend's dense kernels (the barrier Hessian's rank updates,
# the whitening's triangular solves, the stage QR) are Eigen code, and Eigen
# picks its vector kernels at compile time. On the LMI benchmark's n = 12..16
# cases they were 1.4-2.1x faster with the machine's vector units
# (docs/ipopt_backend.md). The README's commands build lpv on the machine that
# runs it, so the configuring machine's instruction set is the right default
# (the choice GROMACS makes for its SIMD level); a liblpv built for x86-64-v3
# refuses, with a message, to load on a CPU without it (lpv/core/build_info.cc)
# instead of dying on an illegal instruction.
#
# EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=0 are defined for
# lpv and its consumers whatever the level (lpv/CMakeLists.txt), so that a
# liblpv built for AVX2 and a program compiled for SSE2 can allocate and free
# each other's matrices: Eigen's heap blocks are then always its hand-made
# aligned ones (the original pointer stored before the block, whatever the
# alignment: with AVX Eigen aligns to 32 bytes even when the maximum is 16,
# and glibc's malloc, which it uses directly for 16, would be handed a
# 32-aligned block by free: "double free or corruption" in the consumer
# test), every kernel assumes at most 16-byte alignment (AVX loads are then
# unaligned ones), and fixed-size types have the same layout on both sides.
set(LPV_ARCH "auto" CACHE STRING "Instruction set: auto, baseline, x86-64-v3 or native")
set_property(CACHE LPV_ARCH PROPERTY STRINGS auto baseline x86-64-v3 native)
# The older switch, kept for existing build directories and scripts.
option(LPV_NATIVE "Same as LPV_ARCH=native" OFF)
if(LPV_NATIVE)
  if(NOT LPV_ARCH STREQUAL "auto" AND NOT LPV_ARCH STREQUAL "native")
    message(FATAL_ERROR "LPV_NATIVE=ON and LPV_ARCH=${LPV_ARCH} contradict each other: "
                        "set LPV_NATIVE=OFF (it is kept in the cache) or LPV_ARCH=native")
  endif()
  set(LPV_ARCH native)
endif()

include(CheckCXXCompilerFlag)
set(LPV_ARCH_FLAGS "")
set(LPV_ARCH_CHECK_V3 OFF)
if(LPV_ARCH STREQUAL "auto")
  check_cxx_compiler_flag(-march=x86-64-v3 LPV_COMPILER_HAS_X86_64_V3)
  set(lpv_host_v3 OFF)
  if(LPV_COMPILER_HAS_X86_64_V3 AND NOT CMAKE_CROSSCOMPILING)
    try_run(lpv_cpu_run lpv_cpu_compiled ${CMAKE_BINARY_DIR}/lpv_cpu_probe
            ${PROJECT_SOURCE_DIR}/cmake/cpu_probe.cc
            RUN_OUTPUT_VARIABLE lpv_cpu_output)
    if(lpv_cpu_compiled AND lpv_cpu_run EQUAL 0 AND lpv_cpu_output MATCHES "x86-64-v3")
      set(lpv_host_v3 ON)
    elseif(NOT lpv_cpu_compiled OR NOT lpv_cpu_run EQUAL 0)
      message(STATUS "lpv: the CPU probe (cmake/cpu_probe.cc) did not compile or run; "
                     "building for the baseline (set LPV_ARCH to choose)")
    endif()
  endif()
  if(lpv_host_v3)
    set(LPV_ARCH_RESOLVED x86-64-v3)
  else()
    set(LPV_ARCH_RESOLVED baseline)
  endif()
else()
  set(LPV_ARCH_RESOLVED ${LPV_ARCH})
endif()

# -ffp-contract=off with FMA: GCC would otherwise fuse a * b + c in scalar
# code wherever it likes, so that the same source rounds differently from the
# baseline build (the lesson's filter and control law are reproduced bit for
# bit by tests/schedule); Eigen's kernels call the FMA intrinsics themselves.
if(LPV_ARCH_RESOLVED STREQUAL "x86-64-v3")
  set(LPV_ARCH_FLAGS -march=x86-64-v3 -ffp-contract=off)
  set(LPV_ARCH_CHECK_V3 ON)
elseif(LPV_ARCH_RESOLVED STREQUAL "native")
  set(LPV_ARCH_FLAGS -march=native -ffp-contract=off)
elseif(NOT LPV_ARCH_RESOLVED STREQUAL "baseline")
  message(FATAL_ERROR "LPV_ARCH must be auto, baseline, x86-64-v3 or native, not '${LPV_ARCH}'")
endif()
message(STATUS "lpv instruction set: ${LPV_ARCH_RESOLVED} (LPV_ARCH=${LPV_ARCH})")
if(LPV_ARCH_FLAGS)
  add_compile_options(${LPV_ARCH_FLAGS})
endif()
# GCC 12 with AVX reports -Warray-bounds on Eigen's copy of a fixed-size
# Vector2d/Vector3d into a dynamic vector: the 4-double packet loop it warns
# about runs zero times for 2 or 3 entries, but its bound depends on the
# destination pointer's alignment, which GCC cannot see (34 warnings in 11
# test files at the first x86-64-v3 build). The sanitizer build keeps checking
# real out-of-bounds accesses.
set(LPV_ARCH_WARNING_FLAGS "")
if(LPV_ARCH_FLAGS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(LPV_ARCH_WARNING_FLAGS -Wno-array-bounds)
endif()
