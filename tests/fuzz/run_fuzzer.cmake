# One bounded fuzzing run: FUZZER for SECONDS over a fresh copy of CORPUS in WORK, crash
# artifacts in WORK/artifacts. Prints libFuzzer's "Done N runs in S second(s)" and the summary
#   NAME: N executions in S s, 0 crashes
# and fails on a crash, an invariant violation, a sanitizer report, a leak or a hang.
# -DFUZZER= -DNAME= -DCORPUS= -DWORK= -DSECONDS=
cmake_minimum_required(VERSION 3.20)
foreach(var FUZZER NAME CORPUS WORK SECONDS)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_fuzzer.cmake: -D${var}= is required")
  endif()
endforeach()
if(NOT IS_DIRECTORY "${CORPUS}")
  message(FATAL_ERROR "${NAME}: no seed corpus ${CORPUS}")
endif()

# A copy: the run adds what it finds there, the repository's seeds stay as they are.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/artifacts")
file(COPY "${CORPUS}/" DESTINATION "${WORK}/corpus")
set(ENV{TMPDIR} "${WORK}")
# A leak or a second-long input is a finding as much as a crash.
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=0")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
string(TIMESTAMP started "%s" UTC)
execute_process(COMMAND "${FUZZER}" -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
                        -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/
                        "${WORK}/corpus"
                WORKING_DIRECTORY "${WORK}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP finished "%s" UTC)
math(EXPR elapsed "${finished} - ${started}")
file(WRITE "${WORK}/fuzzer.log" "${out}${err}")

string(REGEX MATCH "Done ([0-9]+) runs in ([0-9]+) second" done "${err}")
set(runs "${CMAKE_MATCH_1}")
set(seconds "${CMAKE_MATCH_2}")
file(GLOB crashes "${WORK}/artifacts/*")
list(LENGTH crashes crash_count)
if(NOT rc STREQUAL "0" OR NOT done)
  if(crash_count EQUAL 0)
    set(crash_count 1)
  endif()
  string(REGEX MATCH "stat::number_of_executed_units: *([0-9]+)" _ "${err}")
  set(runs "${CMAKE_MATCH_1}")
  string(LENGTH "${err}" len)
  if(len GREATER 12000)
    math(EXPR from "${len} - 12000")
    string(SUBSTRING "${err}" ${from} -1 err)
  endif()
  if(runs STREQUAL "")
    set(runs "?")
  endif()
  message("${err}")
  message("${NAME}: ${runs} executions in ${elapsed} s, ${crash_count} crashes")
  message(FATAL_ERROR "${NAME} failed (exit ${rc}); artifacts: ${WORK}/artifacts, "
                      "full log: ${WORK}/fuzzer.log")
endif()
file(GLOB corpus_files "${WORK}/corpus/*")
list(LENGTH corpus_files corpus_count)
message("libFuzzer: ${done}(s); corpus now ${corpus_count} inputs")
message("${NAME}: ${runs} executions in ${seconds} s, ${crash_count} crashes")
