# The lpv library: every .cc under lpv/ (except the CLI), the solver adapters
# under solvers/, and the built-in problems under problems/. Sources are found
# by glob per module so that a new file in a module needs no edit here.
file(GLOB LPV_MODULE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lpv/core/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/model/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/schedule/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/sim/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/lmi/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/analysis/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/falsify/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/campaign/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/synthesis/*.cc
     ${PROJECT_SOURCE_DIR}/solvers/csdp/*.cc
     ${PROJECT_SOURCE_DIR}/solvers/cvode/*.cc
     ${PROJECT_SOURCE_DIR}/solvers/ipopt/*.cc
     ${PROJECT_SOURCE_DIR}/problems/*/*.cc)

add_library(lpv ${LPV_MODULE_SOURCES})
add_library(lpv::lpv ALIAS lpv)
set_target_properties(lpv PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(lpv PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lpv-extras>)
target_compile_features(lpv PUBLIC cxx_std_17)
target_link_libraries(lpv
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE lpv_warnings Boost::headers
          SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          PkgConfig::IPOPT Threads::Threads)
target_compile_definitions(lpv PRIVATE LPV_VERSION_STRING="${PROJECT_VERSION}"
                                       LPV_IPOPT_VERSION="${IPOPT_VERSION}"
                                       LPV_INSTRUCTION_SET="${LPV_ARCH_RESOLVED}"
                                       $<$<BOOL:${LPV_ARCH_CHECK_V3}>:LPV_REQUIRE_X86_64_V3>)
# The same Eigen allocation and alignment in liblpv and in every program that
# uses it, whatever instruction set either is compiled for (cmake/lpv_arch.cmake).
target_compile_definitions(lpv PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
if(BUILD_SHARED_LIBS)
  # liblpv's calls to the Eigen (and other inline) functions it contains bind
  # to its own copies, compiled for its instruction set, never to a program's
  # copies of the same names compiled for another.
  target_link_options(lpv PRIVATE "LINKER:-Bsymbolic-functions")
elseif(LPV_ARCH_CHECK_V3)
  # A static liblpv: link the CPU check (lpv/core/build_info.cc) into every program.
  target_link_options(lpv INTERFACE "LINKER:--undefined=lpv_instruction_set_guard")
endif()

# CSDP (Debian libsdp-dev) for the second-opinion SDP backend in solvers/csdp.
# The shared libsdp is required: solvers/csdp/csdp_solver.cc replaces its
# initparams() and user_exit() hooks, which libsdp.so calls through its PLT
# (the Debian libsdp.a is not position-independent either). libsdp.so needs
# LAPACK and BLAS (ldd: liblapack, libblas, libm; no OpenMP); its headers need
# no compile definitions (Debian's blockmat.h uses int indices, no NOSHORTS).
find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
find_library(CSDP_LIBRARY NAMES libsdp.so sdp)
find_package(LAPACK REQUIRED)
if(NOT CSDP_INCLUDE_DIR OR NOT CSDP_LIBRARY)
  message(FATAL_ERROR "CSDP (libsdp-dev) not found: headers ${CSDP_INCLUDE_DIR}, library ${CSDP_LIBRARY}")
endif()
target_include_directories(lpv SYSTEM PRIVATE ${CSDP_INCLUDE_DIR})
target_link_libraries(lpv PRIVATE ${CSDP_LIBRARY} ${LAPACK_LIBRARIES} ${CMAKE_DL_LIBS} m)
# CSDP's headers carry no version: take the Debian package's, for the
# evidence packages (only evidence.cc needs it, so only it is recompiled when
# it changes).
execute_process(COMMAND dpkg-query -W -f=\${Version} libsdp-dev
                OUTPUT_VARIABLE CSDP_VERSION RESULT_VARIABLE csdp_version_status ERROR_QUIET)
if(NOT csdp_version_status EQUAL 0 OR CSDP_VERSION STREQUAL "")
  set(CSDP_VERSION "unknown")
endif()
set_property(SOURCE ${PROJECT_SOURCE_DIR}/lpv/analysis/evidence.cc APPEND PROPERTY
             COMPILE_DEFINITIONS LPV_CSDP_VERSION="${CSDP_VERSION}")


# The command-line program.
file(GLOB LPV_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lpv/cli/*.cc)
add_executable(lpv_cli ${LPV_CLI_SOURCES})
set_target_properties(lpv_cli PROPERTIES OUTPUT_NAME lpv)
target_link_libraries(lpv_cli PRIVATE lpv lpv_warnings Boost::program_options)
target_compile_definitions(lpv_cli PRIVATE LPV_VERSION_STRING="${PROJECT_VERSION}")
