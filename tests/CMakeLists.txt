# One GoogleTest executable per *_test.cc (named after its unit), registered with CTest.
file(GLOB_RECURSE LPV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER LPV_TEST_SOURCES EXCLUDE REGEX "/consumer/")
foreach(src ${LPV_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lpv lpv_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LPV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LPV_CLI_PATH="$<TARGET_FILE:lpv_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Extra test helpers (shared code used by several tests) live in tests/support.
