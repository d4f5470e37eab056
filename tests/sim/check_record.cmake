# A band-limited displacement record (make_record.py) through sdre-sil's tracking mode:
#   cmake -DPYTHON=python3 -DGENERATOR=make_record.py -DTOOL=sdre-sil -DCAPACITY=record_capacity
#         -DWORK=dir -DSEED=11 -DPEAK_SPEED=0.3 -DRATE=1000 -DBANDWIDTH_HZ=8
#         -DMAX_ERROR_M=1e-3 | -DDEFICIT_MARGIN_M=5e-4   -P this
# The run must complete, finite, fault-free, inside the 0.19 m stroke, with max |y - y_table| at
# most MAX_ERROR_M, or at most the record's capacity deficit (record_capacity: what any follower
# loses where the record asks more speed than the valve gives) plus DEFICIT_MARGIN_M. MAX_ERROR_M asserts a record inside the capacity (deficit 0),
# DEFICIT_MARGIN_M one beyond it (deficit > 0).
#   cmake ... -DMODE=deterministic -P this: the same seed gives the same file, another seed not.
file(MAKE_DIRECTORY ${WORK})
set(record ${WORK}/record.csv)

function(make_record seed out)
  execute_process(COMMAND ${PYTHON} -B ${GENERATOR} --seed ${seed} --peak-speed ${PEAK_SPEED}
                          --rate ${RATE} --out ${out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE gen_out ERROR_VARIABLE gen_err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_record.py exit ${rc}\n${gen_out}\n${gen_err}")
  endif()
  message(STATUS "${gen_out}")
endfunction()

if(MODE STREQUAL "deterministic")
  make_record(${SEED} ${WORK}/a.csv)
  make_record(${SEED} ${WORK}/b.csv)
  math(EXPR other "${SEED} + 1")
  make_record(${other} ${WORK}/c.csv)
  file(SHA256 ${WORK}/a.csv ha)
  file(SHA256 ${WORK}/b.csv hb)
  file(SHA256 ${WORK}/c.csv hc)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "seed ${SEED} gave two different records")
  endif()
  if(ha STREQUAL hc)
    message(FATAL_ERROR "seeds ${SEED} and ${other} gave the same record")
  endif()
  # zero start and end: the first and the last data rows
  file(STRINGS ${WORK}/a.csv rows REGEX "^[0-9]")
  list(GET rows 0 first)
  list(GET rows -1 last)
  if(NOT first MATCHES ",0$" OR NOT last MATCHES ",0$")
    message(FATAL_ERROR "the record does not start and end at 0: '${first}' ... '${last}'")
  endif()
  return()
endif()

make_record(${SEED} ${record})
execute_process(COMMAND ${CAPACITY} ${record} ${BANDWIDTH_HZ}
                RESULT_VARIABLE rc OUTPUT_VARIABLE capacity ERROR_VARIABLE cap_err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "record_capacity exit ${rc}\n${cap_err}")
endif()
string(JSON deficit GET "${capacity}" capacity_deficit_m)
string(JSON peak_speed GET "${capacity}" peak_speed_m_s)
string(JSON above GET "${capacity}" time_above_capacity_s)

set(json ${WORK}/metrics.json)
execute_process(COMMAND ${TOOL} --controller tracking --trajectory ${record}
                        --trajectory-bandwidth ${BANDWIDTH_HZ} --metrics ${json} --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
endif()
file(READ ${json} j)
foreach(key completed max_abs_error_m rms_error_m max_abs_position_run_m max_abs_u_V faults
            fault_ticks saturated_ticks)
  string(JSON ${key} ERROR_VARIABLE missing GET "${j}" ${key})
  if(missing)
    set(${key} "n/a")
  endif()
endforeach()
if(DEFINED MAX_ERROR_M)
  set(bound ${MAX_ERROR_M})
  set(why "fixed bound")
else()
  # math(EXPR) is integer-only
  execute_process(COMMAND ${PYTHON} -B -c "print(repr(${deficit} + ${DEFICIT_MARGIN_M}))"
                  OUTPUT_VARIABLE bound OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(why "capacity deficit ${deficit} m + ${DEFICIT_MARGIN_M} m")
endif()
message(STATUS "record seed ${SEED}, ${RATE} Hz, peak speed ${PEAK_SPEED} m/s (smoothed "
               "${peak_speed}), smoother ${BANDWIDTH_HZ} Hz: max |error| ${max_abs_error_m} m "
               "(bound ${bound} m: ${why}), rms ${rms_error_m} m, capacity deficit ${deficit} m "
               "over ${above} s, saturated ticks ${saturated_ticks}, max |u| ${max_abs_u_V} V, "
               "max |y| ${max_abs_position_run_m} m, faults ${faults}")
if(NOT completed STREQUAL "ON" AND NOT completed STREQUAL "true")
  message(FATAL_ERROR "run did not complete")
endif()
if(NOT faults EQUAL 0 OR NOT fault_ticks EQUAL 0)
  message(FATAL_ERROR "faults latched: ${faults} (${fault_ticks} safe ticks)")
endif()
if(NOT max_abs_position_run_m LESS_EQUAL 0.19)
  message(FATAL_ERROR "left the 0.19 m stroke: ${max_abs_position_run_m} m")
endif()
if(DEFINED MAX_ERROR_M AND NOT deficit EQUAL 0)
  message(FATAL_ERROR "the record is not inside the capacity: deficit ${deficit} m")
endif()
if(DEFINED DEFICIT_MARGIN_M AND NOT deficit GREATER 0)
  message(FATAL_ERROR "the record is not beyond the capacity: deficit ${deficit} m")
endif()
if(NOT max_abs_error_m LESS_EQUAL bound)
  message(FATAL_ERROR "max |error| ${max_abs_error_m} m above ${bound} m (${why})")
endif()
