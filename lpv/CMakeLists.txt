# The lpv library, built in layers (docs/design.md, "Layers"). Each layer is
# an object library compiled with an include path that holds only its own
# headers and those of the layers it is declared to use: its directory is
# reached through a link under ${LPV_LAYER_INCLUDE}/<layer>/, never through
# the source root, so an #include that climbs back up a layer does not
# compile. liblpv (lpv::lpv, the one installed target) is made of all the
# layers' objects. Sources are found by glob per layer, so that a new file
# needs no edit here.
set(LPV_LAYER_INCLUDE ${PROJECT_BINARY_DIR}/layer_include)

# Usage requirements every layer compiles with (not installed: the umbrella
# states its own below).
add_library(lpv_layer_base INTERFACE)
target_compile_features(lpv_layer_base INTERFACE cxx_std_17)
target_link_libraries(lpv_layer_base INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(lpv_layer_base INTERFACE EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)

# lpv_layer(NAME DIR [USES layer...] [LIBS target...]): the layer lpv_<NAME>
# of the sources in DIR (relative to the source root; its subdirectories are
# its own, e.g. lpv/core/internal), which may include the headers of the
# layers in USES (and, transitively, what they use) and compiles against
# LIBS (third-party headers; linking is the umbrella's).
set(LPV_LAYERS "")
function(lpv_layer name)
  cmake_parse_arguments(L "" "DIR" "USES;LIBS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${L_DIR}/*.cc)
  set(root ${LPV_LAYER_INCLUDE}/${name})
  get_filename_component(parent ${root}/${L_DIR} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${root}/${L_DIR})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${L_DIR} ${root}/${L_DIR} SYMBOLIC)
  endif()
  add_library(lpv_${name} OBJECT ${sources})
  target_include_directories(lpv_${name} PUBLIC $<BUILD_INTERFACE:${root}>)
  set(uses "")
  foreach(u ${L_USES})
    list(APPEND uses lpv_${u})
  endforeach()
  target_link_libraries(lpv_${name} PUBLIC lpv_layer_base ${uses} PRIVATE lpv_warnings ${L_LIBS})
  set(LPV_LAYERS ${LPV_LAYERS} lpv_${name} PARENT_SCOPE)
endfunction()

lpv_layer(core      DIR lpv/core)
lpv_layer(model     DIR lpv/model     USES core)
lpv_layer(lmi       DIR lpv/lmi       USES core)
lpv_layer(schedule  DIR lpv/schedule  USES model)
lpv_layer(sim       DIR lpv/sim       USES schedule)
lpv_layer(analysis  DIR lpv/analysis  USES lmi schedule)
lpv_layer(falsify   DIR lpv/falsify   USES analysis sim)
lpv_layer(campaign  DIR lpv/campaign  USES falsify)
lpv_layer(synthesis DIR lpv/synthesis USES falsify)
# Trim of nonlinear plant files (NLPs through lpv/core/nlp_solver.h).
lpv_layer(trim      DIR lpv/trim      USES model)
# Registered plants and the workflows over them.
lpv_layer(plant     DIR lpv/plant     USES campaign synthesis)
# Backends: they implement the factories lpv/lmi and lpv/sim declare.
lpv_layer(ipopt     DIR solvers/ipopt USES lmi LIBS PkgConfig::IPOPT)
lpv_layer(csdp      DIR solvers/csdp  USES lmi)
lpv_layer(cvode     DIR solvers/cvode USES sim
          LIBS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
# The lesson's example: a registered plant over the library (above it).
lpv_layer(lesson    DIR examples/lesson USES plant)

set(LPV_LAYER_OBJECTS "")
foreach(layer ${LPV_LAYERS})
  list(APPEND LPV_LAYER_OBJECTS $<TARGET_OBJECTS:${layer}>)
endforeach()
add_library(lpv ${LPV_LAYER_OBJECTS})
add_library(lpv::lpv ALIAS lpv)
set_target_properties(lpv PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(lpv PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lpv-extras>)
target_compile_features(lpv PUBLIC cxx_std_17)
target_link_libraries(lpv
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          PkgConfig::IPOPT Threads::Threads)
# The versions and the instruction set, for lpv/core/build_info.cc and the
# evidence packages (lpv/analysis/evidence.cc).
foreach(layer lpv_core lpv_analysis)
  target_compile_definitions(${layer} PRIVATE LPV_VERSION_STRING="${PROJECT_VERSION}"
                                              LPV_IPOPT_VERSION="${IPOPT_VERSION}"
                                              LPV_INSTRUCTION_SET="${LPV_ARCH_RESOLVED}"
                                              $<$<BOOL:${LPV_ARCH_CHECK_V3}>:LPV_REQUIRE_X86_64_V3>)
endforeach()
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
target_include_directories(lpv_csdp SYSTEM PRIVATE ${CSDP_INCLUDE_DIR})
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
