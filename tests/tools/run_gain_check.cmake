# Runs sdre-gain on a reference file and checks its output with sdre-check-gains:
#   cmake -DGAIN=... -DREF=... -DCHECKER=... -DOUT=... -DMAX_E=... [-DMETHOD=...]
#         [-DEDGE_RESOLUTION=...] -P this
set(args --input ${REF})
if(METHOD)
  list(APPEND args --method ${METHOD})
endif()
execute_process(COMMAND ${GAIN} ${args} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-gain exited with ${rc}")
endif()
set(check_args reference ${REF} ${OUT} ${MAX_E})
if(EDGE_RESOLUTION)
  list(APPEND check_args --edge-resolution ${EDGE_RESOLUTION})
endif()
execute_process(COMMAND ${CHECKER} ${check_args} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sdre-check-gains: output outside e <= ${MAX_E} or a status differs")
endif()
