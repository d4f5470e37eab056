# gcov instrumentation (SDRE_COVERAGE) for tools/coverage, which reports firmware/ with gcovr
# (docs/coverage.md). Every target of the tree is compiled and linked with --coverage: the core
# library, and every test and tool that links it, so that each executable carries libgcov and
# the core's counters add up over all of them. -O0 keeps one line of source one place in the
# object code, so that line and branch counts map back to the source as written.
if(NOT SDRE_COVERAGE)
  return()
endif()
if(CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "SDRE_COVERAGE: gcov counters are written by the host; use a host build")
endif()
if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "SDRE_COVERAGE needs gcc (gcovr reads gcc's .gcno/.gcda), "
                      "not ${CMAKE_C_COMPILER_ID}")
endif()
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  message(WARNING "SDRE_COVERAGE: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}', the coverage "
                  "preset uses Debug; -O0 -g are added regardless")
endif()
add_compile_options(--coverage -O0 -g)
add_link_options(--coverage)
