# sdre-sil's fault metrics end to end.
# MODE=soak: --duration DURATION --fault-campaign SEED must complete with every injected fault
#   detected, no false alarm, no forced clear, no non-finite command, and (on stderr) the same
#   peak resident set after a third of the run as at its end (not compared under ASan, SANITIZED).
# MODE=names: a frozen spool reading from 2 s must give first_fault_s 2.099 s (100 repeats of the
#   last live reading) and fault_names ["spool_frozen"]; a clean run null and [].
file(MAKE_DIRECTORY ${WORK})
set(json ${WORK}/metrics.json)
if(MODE STREQUAL "soak")
  execute_process(COMMAND ${TOOL} --duration ${DURATION} --fault-campaign ${SEED} --metrics ${json}
                          --quiet
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
  endif()
  file(READ ${json} j)
  foreach(key campaign_injected campaign_detected campaign_missed campaign_false_alarms
              campaign_forced_clears nonfinite_commands ticks completed)
    string(JSON ${key} GET "${j}" ${key})
  endforeach()
  message(STATUS "${campaign_injected} injected, ${campaign_detected} detected, "
                 "${campaign_false_alarms} false alarms, ${ticks} ticks; ${err}")
  if(NOT completed STREQUAL "ON" AND NOT completed STREQUAL "true")
    message(FATAL_ERROR "run did not complete")
  endif()
  if(campaign_injected LESS 5 OR NOT campaign_detected EQUAL campaign_injected OR
     NOT campaign_missed EQUAL 0 OR NOT campaign_false_alarms EQUAL 0 OR
     NOT campaign_forced_clears EQUAL 0 OR NOT nonfinite_commands EQUAL 0)
    message(FATAL_ERROR "campaign failed: ${j}")
  endif()
  if(NOT err MATCHES "max RSS ([0-9]+) KiB after 1/3 of the ticks, ([0-9]+) KiB at the end")
    message(FATAL_ERROR "no resident-set line on stderr: ${err}")
  endif()
  if(SANITIZED)
    # ASan keeps freed blocks in its quarantine and maps shadow pages as memory is touched, so
    # the resident set measures the instrumentation; LeakSanitizer checks the run at its exit.
    message(STATUS "sanitized build: the resident set is not compared (LeakSanitizer runs)")
  elseif(NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2)
    message(FATAL_ERROR "memory grew: ${CMAKE_MATCH_1} KiB at 1/3, ${CMAKE_MATCH_2} KiB at the end")
  endif()
else()
  execute_process(COMMAND ${TOOL} --duration 3 --fault spool:stuck:2 --metrics ${json} --quiet
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
  endif()
  file(READ ${json} j)
  string(JSON first GET "${j}" first_fault_s)
  string(JSON names GET "${j}" fault_names)
  string(JSON count LENGTH "${j}" fault_names)
  string(JSON name0 GET "${j}" fault_names 0)
  message(STATUS "first_fault_s ${first}, fault_names ${names}")
  if(NOT first EQUAL 2.099 OR NOT count EQUAL 1 OR NOT name0 STREQUAL "spool_frozen")
    message(FATAL_ERROR "expected 2.099 and [\"spool_frozen\"], got ${first} and ${names}")
  endif()
  execute_process(COMMAND ${TOOL} --duration 3 --metrics ${json} --quiet RESULT_VARIABLE rc)
  file(READ ${json} j)
  string(JSON type TYPE "${j}" first_fault_s)
  string(JSON count LENGTH "${j}" fault_names)
  if(NOT rc EQUAL 0 OR NOT type STREQUAL "NULL" OR NOT count EQUAL 0)
    message(FATAL_ERROR "a clean run: first_fault_s ${type}, ${count} fault names")
  endif()
endif()
