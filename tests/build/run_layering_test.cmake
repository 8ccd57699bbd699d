# The layers of lpv/CMakeLists.txt refuse an #include that climbs back up:
# a file compiled with the include path of the model layer (its own headers
# and core's, as the build gives it) can include lpv/model and lpv/core
# headers, and cannot include lpv/analysis, lpv/campaign or examples/lesson.
# Run by CTest (tests/CMakeLists.txt) with -DCXX=... -DLAYERS=<build>/layer_include -DWORK=dir.
file(MAKE_DIRECTORY ${WORK})
set(flags -std=c++17 -fsyntax-only -I${LAYERS}/model -I${LAYERS}/core)

function(try_include header expect_ok)
  string(MAKE_C_IDENTIFIER ${header} stem)
  set(src ${WORK}/${stem}.cc)
  file(WRITE ${src} "#include \"${header}\"\nint main() { return 0; }\n")
  execute_process(COMMAND ${CXX} ${flags} ${src} RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_QUIET)
  if(expect_ok AND NOT status EQUAL 0)
    message(FATAL_ERROR "layering: ${header} should compile in the model layer:\n${err}")
  endif()
  if(NOT expect_ok)
    if(status EQUAL 0)
      message(FATAL_ERROR "layering: the model layer could include ${header}, a layer above it")
    endif()
    if(NOT err MATCHES "No such file")
      message(FATAL_ERROR "layering: ${header} failed for another reason than its absence:\n${err}")
    endif()
  endif()
  message(STATUS "layering: ${header}: ${status} as expected")
endfunction()

try_include(lpv/model/signal.h TRUE)
try_include(lpv/core/error.h TRUE)
try_include(lpv/analysis/certify.h FALSE)
try_include(lpv/campaign/campaign.h FALSE)
try_include(examples/lesson/lesson_axis.h FALSE)
try_include(solvers/ipopt/lmi_nlp.h FALSE)
