# Runs TOOL with ARGS (a list) and fails unless it exits with EXPECT_RC and, when EXPECT_STDOUT
# is given, prints exactly that line on stdout, and, when EXPECT_STDERR is given, prints a match
# of that regular expression on stderr.
execute_process(COMMAND ${TOOL} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "${TOOL} ${ARGS}: exit ${rc}, expected ${EXPECT_RC}\n${out}\n${err}")
endif()
if(DEFINED EXPECT_STDOUT AND NOT out STREQUAL "${EXPECT_STDOUT}\n")
  message(FATAL_ERROR "${TOOL} ${ARGS}: printed '${out}', expected '${EXPECT_STDOUT}'")
endif()
if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "${TOOL} ${ARGS}: stderr '${err}' does not match '${EXPECT_STDERR}'")
endif()
