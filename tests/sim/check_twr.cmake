# sdre-twr on a repeated test (docs/drive-correction.md):
#   cmake -DTOOL=sdre-twr -DWORK=dir "-DARGS=..." -DITERATIONS=20 [-DRECORD_ARGS=...
#         -DPYTHON=python3 -DGENERATOR=make_record.py] [-DFIRST_MIN_M=..] [-DFIFTH_MAX_M=..]
#         [-DLATE_MAX_M=..] [-DLATE_RMS_M=..] [-DDRIVE_ROWS=..] [-DSIL=sdre-sil] -P this
# With RECORD_ARGS the record is made first and given as --trajectory. Asserted on the metrics
# JSON: every run fault-free; iteration 1's max |y_true - r| above FIRST_MIN_M (there is
# something to correct), iteration 5's <= FIFTH_MAX_M; every iteration 6..ITERATIONS keeps max
# <= LATE_MAX_M and rms <= LATE_RMS_M (no divergence); the drive written has DRIVE_ROWS rows;
# with SIL, iteration 1's max error is the one sdre-sil reports for the same options.
file(MAKE_DIRECTORY ${WORK})
set(args ${ARGS})
if(RECORD_ARGS)
  execute_process(COMMAND ${PYTHON} -B ${GENERATOR} ${RECORD_ARGS} --out ${WORK}/record.csv
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_record.py exit ${rc}\n${out}\n${err}")
  endif()
  list(APPEND args --trajectory ${WORK}/record.csv)
endif()
set(json ${WORK}/twr.json)
execute_process(COMMAND ${TOOL} ${args} --iterations ${ITERATIONS} --metrics ${json}
                        --drive-out ${WORK}/drive.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-twr exit ${rc}\n${err}")
endif()
file(READ ${json} text)
string(JSON count LENGTH "${text}" iterations)
if(NOT count EQUAL ITERATIONS)
  message(FATAL_ERROR "${count} iterations in the metrics, expected ${ITERATIONS}")
endif()
string(JSON first GET "${text}" iterations 0 max_abs_error_m)
string(JSON fifth GET "${text}" iterations 4 max_abs_error_m)
math(EXPR last "${count} - 1")
foreach(i RANGE 0 ${last})
  string(JSON faults GET "${text}" iterations ${i} faults)
  if(NOT faults EQUAL 0)
    math(EXPR n "${i} + 1")
    message(FATAL_ERROR "iteration ${n} latched faults ${faults}")
  endif()
endforeach()
if(DEFINED FIFTH_MAX_M AND fifth GREATER FIFTH_MAX_M)
  message(FATAL_ERROR "iteration 5: max error ${fifth} m > ${FIFTH_MAX_M} m")
endif()
if(DEFINED FIRST_MIN_M AND NOT first GREATER FIRST_MIN_M)
  message(FATAL_ERROR "iteration 1: max error ${first} m, not above ${FIRST_MIN_M} m: the case "
                      "shows no correction")
endif()
foreach(i RANGE 5 ${last})
  string(JSON m GET "${text}" iterations ${i} max_abs_error_m)
  string(JSON r GET "${text}" iterations ${i} rms_error_m)
  math(EXPR n "${i} + 1")
  if(DEFINED LATE_MAX_M AND m GREATER LATE_MAX_M)
    message(FATAL_ERROR "iteration ${n}: max error ${m} m > ${LATE_MAX_M} m")
  endif()
  if(DEFINED LATE_RMS_M AND r GREATER LATE_RMS_M)
    message(FATAL_ERROR "iteration ${n}: rms error ${r} m > ${LATE_RMS_M} m")
  endif()
endforeach()
# iteration 1 is sdre-sil's own run: the same max error as sdre-sil reports
if(SIL)
  execute_process(COMMAND ${SIL} ${args} --quiet --metrics ${WORK}/sil.json
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sdre-sil exit ${rc}\n${err}")
  endif()
  file(READ ${WORK}/sil.json sil_text)
  string(JSON sil_max GET "${sil_text}" max_abs_error_m)
  if(first LESS sil_max OR first GREATER sil_max)
    message(FATAL_ERROR "iteration 1: max error ${first} m, sdre-sil's ${sil_max} m")
  endif()
endif()
file(STRINGS ${WORK}/drive.csv rows REGEX "^[0-9]")
list(LENGTH rows drive_rows)
if(DEFINED DRIVE_ROWS AND NOT drive_rows EQUAL DRIVE_ROWS)
  message(FATAL_ERROR "the drive has ${drive_rows} rows, expected ${DRIVE_ROWS}")
endif()
message(STATUS "max error: iteration 1 ${first} m, iteration 5 ${fifth} m; drive ${drive_rows} rows")
