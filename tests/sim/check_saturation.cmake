# One sdre-sil run whose saturated_ticks metric must equal the log's own count of ticks whose
# command u_V sits at a DAC limit (+/-DAC_LIMIT_V, the default configuration's range):
#   cmake -DTOOL=sdre-sil -DWORK=dir "-DARGS=--amplitude;0.1;--frequency;3" -DDAC_LIMIT_V=10
#         -DEXPECT=positive|zero -P this
# EXPECT=positive: the run must saturate (count > 0); zero: it must never reach a limit. The
# metrics must also name the controller of the run (CONTROLLER: paper or tracking).
file(MAKE_DIRECTORY ${WORK})
set(json ${WORK}/metrics.json)
set(log ${WORK}/log.csv)
execute_process(COMMAND ${TOOL} ${ARGS} --metrics ${json} --log ${log} --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-sil exit ${rc}\n${out}\n${err}")
endif()
file(READ ${json} metrics)
string(JSON saturated GET "${metrics}" saturated_ticks)
string(JSON controller GET "${metrics}" controller)
string(JSON ticks GET "${metrics}" ticks)

# The log's column of u_V, found by name; a row is at a limit when that field is exactly the
# limit (the log writes 10.0 as "10", and a clamped command is the limit itself).
file(STRINGS ${log} header LIMIT_COUNT 1)
string(REPLACE "," ";" columns "${header}")
list(FIND columns u_V column)
if(column LESS 1)
  message(FATAL_ERROR "no u_V column in ${log}: ${header}")
endif()
file(STRINGS ${log} rows)
list(LENGTH rows nrows)
math(EXPR nrows "${nrows} - 1")
if(NOT nrows EQUAL ticks)
  message(FATAL_ERROR "log has ${nrows} rows, metrics ${ticks} ticks")
endif()
string(REPEAT "[^,]*," ${column} prefix)
file(STRINGS ${log} at_limit REGEX "^${prefix}-?${DAC_LIMIT_V},")
list(LENGTH at_limit counted)
message(STATUS "controller ${controller}: saturated_ticks ${saturated}, log rows at +/-${DAC_LIMIT_V} V: ${counted} of ${nrows}")

if(NOT controller STREQUAL CONTROLLER)
  message(FATAL_ERROR "metrics name the controller '${controller}', expected '${CONTROLLER}'")
endif()
if(NOT saturated EQUAL counted)
  message(FATAL_ERROR "saturated_ticks ${saturated}, but ${counted} log rows at a DAC limit")
endif()
if(EXPECT STREQUAL "positive" AND NOT counted GREATER 0)
  message(FATAL_ERROR "the command never reached a DAC limit: the case does not test saturation")
elseif(EXPECT STREQUAL "zero" AND NOT saturated EQUAL 0)
  message(FATAL_ERROR "saturated_ticks ${saturated}, expected 0")
endif()
