cmake_minimum_required(VERSION 3.16)
project(lpv VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options. Defaults are for a user build; the test command (.ci/test) turns on
# -Werror, the benchmarks and a separate ASan/UBSan build.
# ---------------------------------------------------------------------------
option(LPV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LPV_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(LPV_WERROR "Treat compiler warnings as errors" OFF)
option(LPV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_SHARED_LIBS "Build lpv as a shared library" ON)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# LPV_ARCH (auto: x86-64-v3 on a machine that has it) and LPV_NATIVE.
include(cmake/lpv_arch.cmake)

# ---------------------------------------------------------------------------
# Dependencies: installed packages only (Debian), nothing vendored or fetched.
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.70 REQUIRED COMPONENTS program_options)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)  # campaign worker threads
# Ipopt through pkg-config: it adds -DHAVE_CSTDDEF, without which Ipopt 3.11's headers fail.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Warnings for everything we compile ourselves.
add_library(lpv_warnings INTERFACE)
target_compile_options(lpv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       ${LPV_ARCH_WARNING_FLAGS} $<$<BOOL:${LPV_WERROR}>:-Werror>)
if(LPV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lpv)

if(LPV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(LPV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------
# Install: library, public headers, the CLI, and an exported package config so
# that consumers write find_package(lpv) and link lpv::lpv.
# ---------------------------------------------------------------------------
install(TARGETS lpv EXPORT lpvTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_target_properties(lpv_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lpv_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY lpv/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpv
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "internal" EXCLUDE)
# The examples (the lesson's loop, a registered plant) are part of liblpv;
# their headers keep their "examples/..." include paths under include/lpv-extras.
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpv-extras/examples
        FILES_MATCHING PATTERN "*.h")
install(EXPORT lpvTargets NAMESPACE lpv:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lpv)
configure_package_config_file(cmake/lpvConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lpvConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lpv)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lpvConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lpvConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lpvConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lpv)
