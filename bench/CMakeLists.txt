# Google Benchmark programs (built with -DLPV_BUILD_BENCHMARKS=ON). Each
# *_bench.cc is one program; bench/support holds shared helpers (allocation
# counting), compiled into every program together with the one malloc counter
# of the project (tests/support/malloc_counter.cc). A smoke test runs each
# program with a minimal time per benchmark in CTest (label "bench").
file(GLOB LPV_BENCH_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
list(APPEND LPV_BENCH_SUPPORT ${PROJECT_SOURCE_DIR}/tests/support/malloc_counter.cc)
file(GLOB LPV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${LPV_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The malloc counter interposes the C allocator of the program (compiled
  # out under LPV_SANITIZE, where ASan owns malloc).
  add_executable(${name} ${src} ${LPV_BENCH_SUPPORT})
  target_link_libraries(${name} PRIVATE lpv lpv_warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE $<$<BOOL:${LPV_SANITIZE}>:LPV_SANITIZE>)
  if(LPV_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name}_smoke PROPERTIES TIMEOUT 300 LABELS bench)
  endif()
endforeach()

# The Ipopt per-iteration floor (issue 3) calls Ipopt directly, with MUMPS
# and with lpv's dense LDL' behind the MA27 interface.
target_link_libraries(ipopt_floor_bench PRIVATE PkgConfig::IPOPT)

# The LMI solver comparison (issue 3): a tool that builds, solves (Ipopt and
# the CSDP library) and exports one case, and a script that also runs the
# csdp and sdpa binaries and prints the table. `cmake --build . --target
# lmi_compare` runs the full table (long); CTest runs the n = 2, N = 2 smoke
# case.
add_executable(lmi_compare_tool ${CMAKE_CURRENT_SOURCE_DIR}/lmi/lmi_compare_tool.cc
               ${PROJECT_SOURCE_DIR}/tests/support/lmi_test_problems.cc
               ${PROJECT_SOURCE_DIR}/tests/support/synthesis_test_problem.cc)
target_link_libraries(lmi_compare_tool PRIVATE lpv lpv_warnings)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_custom_target(lmi_compare
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lmi/lmi_compare.py
          --tool $<TARGET_FILE:lmi_compare_tool> --out ${CMAKE_CURRENT_BINARY_DIR}/lmi_compare.md
  DEPENDS lmi_compare_tool USES_TERMINAL)
if(LPV_BUILD_TESTS)
  add_test(NAME lmi_compare_smoke
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lmi/lmi_compare.py
                   --tool $<TARGET_FILE:lmi_compare_tool> --smoke)
  set_tests_properties(lmi_compare_smoke PROPERTIES TIMEOUT 300 LABELS bench)
endif()
