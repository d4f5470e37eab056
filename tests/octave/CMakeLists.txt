# The Octave/MATLAB bridge (tools/octave): sdre_gain against the 60-digit reference and against
# sdre-gain bit for bit, sdre_sil against sdre-sil's metrics and log, every error identifier.
# Each test is a script run by octave-cli on the built .mex files (docs/octave.md).
find_program(SDRE_OCTAVE_CLI NAMES octave-cli DOC "Octave without a GUI, runs the octave.* tests")
find_program(SDRE_MKOCTFILE NAMES mkoctfile DOC "Octave's mkoctfile, for the MEX gateways")
if(NOT SDRE_OCTAVE_CLI OR NOT SDRE_MKOCTFILE)
  if(SDRE_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "octave-cli or mkoctfile not found (Debian: octave, liboctave-dev): "
                        "the octave.* tests cannot run")
  endif()
  message(WARNING "octave-cli or mkoctfile not found (Debian: octave, liboctave-dev): the "
                  "octave.* tests are skipped")
  return()
endif()

set(_env "SDRE_GAIN_TOOL=$<TARGET_FILE:sdre-gain>" "SDRE_SIL_TOOL=$<TARGET_FILE:sdre-sil>"
         "SDRE_CHECK_TOOL=$<TARGET_FILE:sdre-check-gains>")
if(SDRE_SANITIZER_PRELOAD)
  # SDRE_SANITIZE: octave-cli is not instrumented but loads the instrumented gateways, so the
  # sanitizer runtimes go first (LD_PRELOAD); Octave's own allocations are not leak-checked.
  list(APPEND _env "LD_PRELOAD=${SDRE_SANITIZER_PRELOAD}" ${SDRE_SANITIZER_ENV})
endif()
foreach(t gain_readme gain_batch gain_errors sil_metrics sil_errors)
  set(_script ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.m)
  if(NOT EXISTS ${_script})
    message(FATAL_ERROR "tests/octave: ${_script} is missing")
  endif()
  add_test(NAME octave.${t}
           COMMAND ${SDRE_OCTAVE_CLI} --no-gui --norc --path ${CMAKE_BINARY_DIR}/octave
                   --path ${CMAKE_CURRENT_SOURCE_DIR} ${_script})
  set_tests_properties(octave.${t} PROPERTIES
    ENVIRONMENT "${_env};SDRE_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/${t}")
endforeach()
