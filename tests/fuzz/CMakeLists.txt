# libFuzzer targets (SDRE_FUZZ, preset fuzz; docs/fuzzing.md). cmake/sdre_sanitize.cmake puts
# ASan + UBSan and libFuzzer's coverage instrumentation on the whole tree; only these targets
# link libFuzzer's driver. Each is a ctest fuzz.<target>: SDRE_FUZZ_SECONDS of fuzzing over a
# copy of its seed corpus (tests/fuzz/corpus/<target>), printing the executions reached.
set(SDRE_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz.<target> ctest fuzzes")
if(NOT SDRE_FUZZ_SECONDS MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "SDRE_FUZZ_SECONDS must be a positive integer, not '${SDRE_FUZZ_SECONDS}'")
endif()

set(_fuzz_targets fuzz_gain fuzz_controller fuzz_parsers)
foreach(target ${_fuzz_targets})
  add_executable(${target} ${target}.c)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${SDRE_STRICT_C_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE sdre_core)
  add_test(NAME fuzz.${target}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> -DNAME=${target}
                   -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${target}
                   -DSECONDS=${SDRE_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  math(EXPR _timeout "${SDRE_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT ${_timeout} RUN_SERIAL ON)
endforeach()
# The readers of the host tools: the state CSV and --generic files, the reference files,
# NAME=VALUE, sdre-sil's options and trajectory files (fmemopen, mkstemp: POSIX).
target_link_libraries(fuzz_parsers PRIVATE sdre_sil_tool sdre_reference sdre_tools_cli
                                           sdre_tools_csv)
target_compile_definitions(fuzz_parsers PRIVATE _POSIX_C_SOURCE=200809L)
