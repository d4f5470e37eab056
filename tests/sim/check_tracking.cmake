# One sdre-sil run in the tracking mode against the tracking goals (docs/tracking.md):
#   cmake -DTOOL=sdre-sil -DWORK=dir "-DARGS=--amplitude;0.02" -DMAX_ERROR_M=1.5e-4
#         [-DMAX_LAG_S=2e-3] -P this
# The metrics are those of the paper mode (max |y - y_d| over the window after the first period,
# the fitted phase lag); the run must also be fault-free and finite.
file(MAKE_DIRECTORY ${WORK})
set(json ${WORK}/metrics.json)
execute_process(COMMAND ${TOOL} --controller tracking ${ARGS} --metrics ${json} --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
endif()
file(READ ${json} metrics)
string(JSON max_error GET "${metrics}" max_abs_error_m)
string(JSON faults GET "${metrics}" faults)
message(STATUS "tracking ${ARGS}: max |error| ${max_error} m (bound ${MAX_ERROR_M}), faults ${faults}")
if(NOT faults EQUAL 0)
  message(FATAL_ERROR "faults latched: ${faults}")
endif()
if(NOT max_error LESS_EQUAL MAX_ERROR_M)
  message(FATAL_ERROR "max |error| ${max_error} m above ${MAX_ERROR_M} m")
endif()
if(DEFINED MAX_LAG_S)
  string(JSON lag GET "${metrics}" phase_lag_s)
  message(STATUS "phase lag ${lag} s (bound +/-${MAX_LAG_S})")
  string(REGEX REPLACE "^-" "" lag "${lag}")  # |lag|
  if(NOT lag LESS_EQUAL MAX_LAG_S)
    message(FATAL_ERROR "|phase lag| ${lag} s above ${MAX_LAG_S} s")
  endif()
endif()
