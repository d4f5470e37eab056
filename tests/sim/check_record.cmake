# A band-limited displacement record (make_record.py) through sdre-sil's tracking mode:
#   cmake -DPYTHON=python3 -DGENERATOR=make_record.py -DTOOL=sdre-sil -DCAPACITY=record_capacity
#         -DWORK=dir -DSEED=11 -DPEAK_SPEED=0.3 -DRATE=1000 -DBANDWIDTH_HZ=8 -DMAX_ERROR_M=5e-4
#         [-DBEYOND=ON [-DUNSHAPED_RATIO=0.75] [-DEVEN_RATIO=0.9] [-DEXCESS_M=2.5e-4]
#          [-DLEAST_ABOVE_M=1.25e-3]]   -P this
# The run must complete, finite, fault-free, inside the 0.19 m stroke, with max |y - y_table| at
# most MAX_ERROR_M. Without BEYOND the record must be inside the valve's capacity (deficit 0 by
# record_capacity) and the speed shaping must leave it untouched; with BEYOND it must be beyond
# (deficit > 0) and shaped, and with UNSHAPED_RATIO the same run without the shaping
# (--speed-shaping 0) must be worse by that factor: the shaping earns its place; with EVEN_RATIO
# so must the same run with the shortfall spread evenly (--speed-shaping-lead 0.5): the default
# lead earns its place. With BEYOND the shaping's least error (speed_shaping_least_error_m, the
# least max error any motion within the speed limits can reach against the file) must be
# record_capacity's brute force over every pair of samples, to 1e-9 m; the run's max error can
# be no less (to 2 %: the plant's piston ran at most 0.01 % faster than the model's limits,
# which lowers the bound by micrometres) and, with
# EXCESS_M, at most that much more; with LEAST_ABOVE_M the least error must be above that (a
# record on which no controller of this valve reaches that error).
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

# one tracking run of the record; the metrics in the caller's variables, prefixed
function(run_record prefix)
  set(json ${WORK}/metrics${prefix}.json)
  execute_process(COMMAND ${TOOL} --controller tracking --trajectory ${record}
                          --trajectory-bandwidth ${BANDWIDTH_HZ} --metrics ${json} --quiet ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
  endif()
  file(READ ${json} j)
  foreach(key completed max_abs_error_m rms_error_m max_abs_position_run_m max_abs_u_V faults
              fault_ticks saturated_ticks speed_limit_rise_m_s speed_shaping_shift_m
              speed_shaping_samples speed_shaping_lead_share speed_shaping_least_error_m
              speed_limit_fall_m_s)
    string(JSON value ERROR_VARIABLE missing GET "${j}" ${key})
    if(missing)
      set(value "n/a")
    endif()
    set(${prefix}${key} "${value}" PARENT_SCOPE)
  endforeach()
endfunction()

run_record("")
message(STATUS "record seed ${SEED}, ${RATE} Hz, peak speed ${PEAK_SPEED} m/s (smoothed "
               "${peak_speed}), smoother ${BANDWIDTH_HZ} Hz: max |error| ${max_abs_error_m} m "
               "(bound ${MAX_ERROR_M} m), rms ${rms_error_m} m, capacity deficit ${deficit} m "
               "over ${above} s; shaped to ${speed_limit_rise_m_s} m/s: ${speed_shaping_samples} "
               "samples, by at most ${speed_shaping_shift_m} m, lead share "
               "${speed_shaping_lead_share}; saturated ticks "
               "${saturated_ticks}, max |u| ${max_abs_u_V} V, max |y| ${max_abs_position_run_m} m, "
               "faults ${faults}")
if(NOT completed STREQUAL "ON" AND NOT completed STREQUAL "true")
  message(FATAL_ERROR "run did not complete")
endif()
if(NOT faults EQUAL 0 OR NOT fault_ticks EQUAL 0)
  message(FATAL_ERROR "faults latched: ${faults} (${fault_ticks} safe ticks)")
endif()
if(NOT max_abs_position_run_m LESS_EQUAL 0.19)
  message(FATAL_ERROR "left the 0.19 m stroke: ${max_abs_position_run_m} m")
endif()
if(BEYOND)
  if(NOT deficit GREATER 0)
    message(FATAL_ERROR "the record is not beyond the capacity: deficit ${deficit} m")
  endif()
  if(NOT speed_shaping_samples GREATER 0)
    message(FATAL_ERROR "a record beyond the capacity was not shaped")
  endif()
  execute_process(COMMAND ${CAPACITY} ${record} ${BANDWIDTH_HZ} ${speed_limit_rise_m_s}
                          ${speed_limit_fall_m_s}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE brute ERROR_VARIABLE brute_err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "record_capacity with limits: exit ${rc}\n${brute_err}")
  endif()
  string(JSON least_brute GET "${brute}" least_error_m)
  execute_process(COMMAND ${PYTHON} -B -c
                          "l=${speed_shaping_least_error_m}; b=${least_brute}; e=${max_abs_error_m}
print(int(abs(l - b) <= 1e-9), int(e >= 0.98 * b), '%.9g' % (e - b))"
                  OUTPUT_VARIABLE verdict OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE " " ";" verdict "${verdict}")
  list(GET verdict 0 same)
  list(GET verdict 1 not_below)
  list(GET verdict 2 excess_m)
  message(STATUS "least error of any motion within the limits: ${speed_shaping_least_error_m} m "
                 "(brute force ${least_brute} m); the run is ${excess_m} m above it")
  if(NOT same EQUAL 1)
    message(FATAL_ERROR "the shaping's least error ${speed_shaping_least_error_m} m is not the "
                        "brute force's ${least_brute} m")
  endif()
  if(NOT not_below EQUAL 1)
    message(FATAL_ERROR "max |error| ${max_abs_error_m} m below the least error of any motion "
                        "within the limits, ${least_brute} m: the metrics or the bound are wrong")
  endif()
  if(DEFINED LEAST_ABOVE_M AND NOT least_brute GREATER LEAST_ABOVE_M)
    message(FATAL_ERROR "the least error of any motion within the limits, ${least_brute} m, is "
                        "not above ${LEAST_ABOVE_M} m")
  endif()
  if(DEFINED EXCESS_M AND NOT excess_m LESS_EQUAL EXCESS_M)
    message(FATAL_ERROR "max |error| ${max_abs_error_m} m more than ${EXCESS_M} m above the least "
                        "error of any motion within the limits, ${least_brute} m")
  endif()
else()
  if(NOT deficit EQUAL 0)
    message(FATAL_ERROR "the record is not inside the capacity: deficit ${deficit} m")
  endif()
  if(NOT speed_shaping_samples EQUAL 0)
    message(FATAL_ERROR "a record inside the capacity was shaped (${speed_shaping_samples} "
                        "samples)")
  endif()
endif()
if(NOT max_abs_error_m LESS_EQUAL MAX_ERROR_M)
  message(FATAL_ERROR "max |error| ${max_abs_error_m} m above ${MAX_ERROR_M} m")
endif()
# The default run against the same record with other options (ARGN): the default's max |error|
# must be at most RATIO times the variant's. VARIANT names the variant in the messages.
function(expect_better prefix ratio variant)
  run_record(${prefix} ${ARGN})
  set(compare "${max_abs_error_m} <= ${ratio} * ${${prefix}max_abs_error_m}")
  execute_process(COMMAND ${PYTHON} -B -c "print(int(${compare}))"
                  OUTPUT_VARIABLE better OUTPUT_STRIP_TRAILING_WHITESPACE)
  message(STATUS "${variant}: max |error| ${${prefix}max_abs_error_m} m, saturated ticks "
                 "${${prefix}saturated_ticks}")
  if(NOT better EQUAL 1)
    message(FATAL_ERROR "the default's ${max_abs_error_m} m is not within ${ratio} of the "
                        "${${prefix}max_abs_error_m} m ${variant}")
  endif()
endfunction()
if(DEFINED UNSHAPED_RATIO)
  expect_better(unshaped_ ${UNSHAPED_RATIO} "without the shaping" --speed-shaping 0)
endif()
if(DEFINED EVEN_RATIO)
  expect_better(even_ ${EVEN_RATIO} "the shortfall spread evenly" --speed-shaping-lead 0.5)
endif()
