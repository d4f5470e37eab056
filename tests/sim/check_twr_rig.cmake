# sdre-twr's rig mode through files only, with sdre-sil standing in for the rig:
#   cmake -DTWR=sdre-twr -DSIL=sdre-sil -DPYTHON=python3 -DGENERATOR=make_record.py -DWORK=dir
#         "-DSIL_ARGS=--controller;tracking;..." -P this
# target R (a short record) -> run 1 (drive R) and an identification run (drive D0 from
# --excitation-out) -> --from-log gives the next drive N -> run 2 (drive N). Asserted: N has R's
# rows and times; run 2's measured max error (sdre-twr --from-log on its log) is below 0.6 of
# run 1's.
file(MAKE_DIRECTORY ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit ${rc}\n${out}\n${err}")
  endif()
endfunction()
set(R ${WORK}/target.csv)
run(${PYTHON} -B ${GENERATOR} --seed 5 --peak-speed 0.2 --pad 1 --rise 1 --strong 3 --decay 2
    --floor 0 --out ${R})
run(${SIL} ${SIL_ARGS} --trajectory ${R} --log ${WORK}/run1.csv --quiet)
run(${TWR} --drive ${R} --excitation-out ${WORK}/d0.csv)
run(${SIL} ${SIL_ARGS} --trajectory ${WORK}/d0.csv --log ${WORK}/run0.csv --quiet --seed 9)
run(${TWR} --from-log ${WORK}/run1.csv --drive ${R} --target ${R} --pair-log ${WORK}/run0.csv
    --pair-drive ${WORK}/d0.csv --drive-out ${WORK}/next.csv --metrics ${WORK}/step1.json
    --twr-start 1 --quiet)
run(${SIL} ${SIL_ARGS} --trajectory ${WORK}/next.csv --log ${WORK}/run2.csv --quiet --seed 2)
run(${TWR} --from-log ${WORK}/run2.csv --drive ${WORK}/next.csv --target ${R}
    --drive-out ${WORK}/next2.csv --metrics ${WORK}/step2.json --twr-start 1 --quiet)

file(STRINGS ${R} r_rows REGEX "^[0-9]")
file(STRINGS ${WORK}/next.csv n_rows REGEX "^[0-9]")
list(LENGTH r_rows nr)
list(LENGTH n_rows nn)
if(NOT nr EQUAL nn)
  message(FATAL_ERROR "next drive: ${nn} rows, the target ${nr}")
endif()
list(GET r_rows -1 r_last)
list(GET n_rows -1 n_last)
string(REGEX REPLACE ",.*" "" r_t "${r_last}")
string(REGEX REPLACE ",.*" "" n_t "${n_last}")
if(r_t LESS n_t OR r_t GREATER n_t)
  message(FATAL_ERROR "next drive ends at ${n_t} s, the target at ${r_t} s")
endif()
file(READ ${WORK}/step1.json s1)
file(READ ${WORK}/step2.json s2)
string(JSON e1 GET "${s1}" iterations 0 measured_max_abs_error_m)
string(JSON e2 GET "${s2}" iterations 0 measured_max_abs_error_m)
message(STATUS "measured max error: run 1 ${e1} m, run 2 ${e2} m")
# CMake has no decimal arithmetic: python compares
run(${PYTHON} -c "import sys; e1, e2 = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if e2 < 0.6 * e1 else 'run 2: %g m, not below 0.6 x run 1 (%g m)' % (e2, e1))" ${e1} ${e2})
