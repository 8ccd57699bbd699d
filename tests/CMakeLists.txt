# One GoogleTest executable per *_test.cc (named after its unit), registered with CTest.
# tests/support/*.cc (shared helpers, among them the malloc counter, which
# interposes the C allocator of the program) is compiled once, as an object
# library whose objects are linked into every test executable (compiling them
# per test made the sanitizer build spend minutes on the same Eigen-heavy
# helpers 45 times). In the sanitizer build LPV_SANITIZE is defined so that
# the counter leaves malloc to ASan.
file(GLOB_RECURSE LPV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER LPV_TEST_SOURCES EXCLUDE REGEX "/consumer/")
file(GLOB LPV_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(lpv_test_support OBJECT ${LPV_TEST_SUPPORT_SOURCES})
target_link_libraries(lpv_test_support PRIVATE lpv lpv_warnings GTest::gtest)
target_compile_definitions(lpv_test_support PRIVATE
  LPV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LPV_CLI_PATH="$<TARGET_FILE:lpv_cli>"
  $<$<BOOL:${LPV_SANITIZE}>:LPV_SANITIZE>)
foreach(src ${LPV_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lpv_test_support lpv lpv_warnings GTest::gtest
                                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LPV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LPV_CLI_PATH="$<TARGET_FILE:lpv_cli>"
    $<$<BOOL:${LPV_SANITIZE}>:LPV_SANITIZE>)
  if(name MATCHES "^ipopt_(scaled|clock|dense)")
    # Tests of solvers/ipopt internals include Ipopt's headers.
    target_link_libraries(${name} PRIVATE PkgConfig::IPOPT)
  endif()

  add_dependencies(${name} lpv_cli)  # CLI tests run the built program
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()



# Install lpv into a scratch prefix and build a downstream project against it
# with find_package(lpv). Not in the sanitizer build: an uninstrumented consumer
# cannot load an ASan-instrumented library.
if(NOT LPV_SANITIZE)
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
endif()

# The instruction-set guard of cmake/lpv_arch.cmake, on emulated CPUs (QEMU
# user mode, installed by .ci/install-deps). Not for -march=native (no guard)
# nor in the sanitizer build (ASan's shadow memory under emulation).
find_program(LPV_QEMU_X86_64 qemu-x86_64)
if(LPV_QEMU_X86_64 AND NOT LPV_SANITIZE AND NOT LPV_ARCH_RESOLVED STREQUAL "native"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME instruction_set_guard
           COMMAND ${CMAKE_COMMAND} -DQEMU=${LPV_QEMU_X86_64} -DLPV=$<TARGET_FILE:lpv_cli>
                   -DEXPECTED=${LPV_ARCH_RESOLVED}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build/run_instruction_set_test.cmake)
  set_tests_properties(instruction_set_guard PROPERTIES TIMEOUT 120
                       SKIP_REGULAR_EXPRESSION "instruction_set_guard: skipped")
endif()

# The layers refuse an include that climbs back up (lpv/CMakeLists.txt).
add_test(NAME layering_refuses_upward_includes
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DLAYERS=${PROJECT_BINARY_DIR}/layer_include
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layering_work -P ${CMAKE_CURRENT_SOURCE_DIR}/build/run_layering_test.cmake)

# The notebooks run as tests (plain Python 3, standard library only).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME notebook_lesson_walkthrough
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/notebooks/lesson_walkthrough.py
                   $<TARGET_FILE:lpv_cli> ${CMAKE_CURRENT_BINARY_DIR}/notebook_out)
  set_tests_properties(notebook_lesson_walkthrough PROPERTIES TIMEOUT 300)
endif()

# The JSON Schemas of docs/schemas/ against problems/, the test fixtures, the
# files lpv writes, malformed samples and the loaders (tests/docs/schema_test.py;
# Debian's python3-jsonschema, installed for /usr/bin/python3 by .ci/install-deps).
find_program(LPV_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LPV_SYSTEM_PYTHON3)
  add_test(NAME docs_schemas
           COMMAND ${LPV_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/docs/schema_test.py
                   $<TARGET_FILE:lpv_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_schemas PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
