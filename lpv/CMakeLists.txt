# The lpv library: every .cc under lpv/ (except the CLI), the solver adapters
# under solvers/, and the built-in problems under problems/. Sources are found
# by glob per module so that a new file in a module needs no edit here.
file(GLOB LPV_MODULE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lpv/core/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/model/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/schedule/*.cc
     ${PROJECT_SOURCE_DIR}/lpv/sim/*.cc
     ${PROJECT_SOURCE_DIR}/solvers/cvode/*.cc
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
          PkgConfig::IPOPT)
target_compile_definitions(lpv PRIVATE LPV_VERSION_STRING="${PROJECT_VERSION}")

# The command-line program.
file(GLOB LPV_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lpv/cli/*.cc)
add_executable(lpv_cli ${LPV_CLI_SOURCES})
set_target_properties(lpv_cli PROPERTIES OUTPUT_NAME lpv)
target_link_libraries(lpv_cli PRIVATE lpv lpv_warnings)
target_compile_definitions(lpv_cli PRIVATE LPV_VERSION_STRING="${PROJECT_VERSION}")
