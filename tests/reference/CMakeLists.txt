# The reference data (tests/data) against their generator (tools/reference/gen_reference.py):
# a few rows of each file recomputed at 60 digits must be identical to the committed ones, and
# the files' headers must carry the generator's seed and row counts (docs/reference.md).
#
# The generator needs a Python with mpmath. FindPython3 may pick an interpreter without it
# (pyenv), so the one it finds is tried first, then the system's.
find_package(Python3 COMPONENTS Interpreter QUIET)
set(_candidates)
if(Python3_EXECUTABLE)
  list(APPEND _candidates ${Python3_EXECUTABLE})
endif()
list(APPEND _candidates /usr/bin/python3)
set(SDRE_REFERENCE_PYTHON "")
foreach(_py IN LISTS _candidates)
  if(EXISTS ${_py})
    execute_process(COMMAND ${_py} -B -c "import mpmath"
                    RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(SDRE_REFERENCE_PYTHON ${_py})
      break()
    endif()
  endif()
endforeach()
if(NOT SDRE_REFERENCE_PYTHON)
  if(SDRE_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "tests/reference: no Python with mpmath (tried ${_candidates}), and "
                        "SDRE_REQUIRE_ALL_TESTS is on; install python3-mpmath")
  endif()
  message(WARNING "tests/reference: no Python with mpmath (tried ${_candidates}); "
                  "the regeneration tests are not registered")
  return()
endif()

set(_generator ${PROJECT_SOURCE_DIR}/tools/reference/gen_reference.py)
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_regenerate.py)
add_test(NAME reference.regenerate_hydraulic
         COMMAND ${SDRE_REFERENCE_PYTHON} -B ${_check} ${_generator}
                 ${SDRE_REFERENCE_DIR}/hydraulic_gains.csv
                 ${CMAKE_CURRENT_BINARY_DIR}/regenerated_hydraulic_gains.csv hydraulic)
add_test(NAME reference.regenerate_generic
         COMMAND ${SDRE_REFERENCE_PYTHON} -B ${_check} ${_generator}
                 ${SDRE_REFERENCE_DIR}/generic_gains.txt
                 ${CMAKE_CURRENT_BINARY_DIR}/regenerated_generic_gains.txt generic)
add_test(NAME reference.regenerate_stiff
         COMMAND ${SDRE_REFERENCE_PYTHON} -B ${_check} ${_generator}
                 ${SDRE_REFERENCE_DIR}/generic_stiff_gains.txt
                 ${CMAKE_CURRENT_BINARY_DIR}/regenerated_generic_stiff_gains.txt stiff)
set_tests_properties(reference.regenerate_hydraulic reference.regenerate_generic
                     reference.regenerate_stiff PROPERTIES TIMEOUT 60 LABELS reference)
