# `TOOL --version` prints exactly "NAME VERSION" and exits 0; --help mentions --version.
# -DTOOL= (empty: the tool is not part of this build) -DNAME= -DVERSION=
cmake_minimum_required(VERSION 3.20)
if(NOT TOOL)
  message("${NAME} is not part of this build")
  return()
endif()
execute_process(COMMAND ${TOOL} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc STREQUAL "0" OR NOT out STREQUAL "${NAME} ${VERSION}\n" OR NOT err STREQUAL "")
  message(FATAL_ERROR "${NAME} --version: exit ${rc}, stdout [${out}], stderr [${err}]; "
                      "expected exit 0, stdout [${NAME} ${VERSION}\\n], no stderr")
endif()
execute_process(COMMAND ${TOOL} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
string(FIND "${out}" "--version" at)
if(NOT rc STREQUAL "0" OR at EQUAL -1)
  message(FATAL_ERROR "${NAME} --help: exit ${rc}, does not mention --version:\n${out}")
endif()
message("${NAME} --version: ${VERSION}")
