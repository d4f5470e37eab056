# The consumer of docs/install.md (tests/install/consumer), copied out of the source tree,
# configured with CMAKE_PREFIX_PATH=PREFIX only, built with the core's strict warning flags and
# run. Its compile commands may search headers only in PREFIX.
# -DPREFIX= -DWORK= -DCONSUMER= -DGENERATOR= -DC_COMPILER= -DC_FLAGS= -DSOURCE_DIR= -DVERSION=
# -DLIBDIR= -DINCLUDEDIR=
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/install_common.cmake)
sdre_clear_search_environment()

file(REMOVE_RECURSE ${WORK})
file(COPY ${CONSUMER}/CMakeLists.txt ${CONSUMER}/main.c DESTINATION ${WORK}/src)
sdre_run(out ${WORK} ${CMAKE_COMMAND} -S ${WORK}/src -B ${WORK}/build -G ${GENERATOR}
         -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_FLAGS=${C_FLAGS}"
         -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
         -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
sdre_run(out ${WORK} ${CMAKE_COMMAND} --build ${WORK}/build --config Release)

# The package came from PREFIX.
file(STRINGS ${WORK}/build/CMakeCache.txt sdre_dir REGEX "^sdre_DIR:")
string(REGEX REPLACE "^sdre_DIR:[A-Z]+=" "" sdre_dir "${sdre_dir}")
sdre_expect_same_dir("sdre_DIR" "${sdre_dir}" "${PREFIX}/${LIBDIR}/cmake/sdre")

# Every header search path of the compile lies in PREFIX; nothing names the source tree.
set(commands_file ${WORK}/build/compile_commands.json)
if(NOT EXISTS ${commands_file})
  message(FATAL_ERROR "${GENERATOR} wrote no ${commands_file}: the include paths cannot be checked")
endif()
file(READ ${commands_file} commands)
string(JSON count LENGTH "${commands}")
if(count EQUAL 0)
  message(FATAL_ERROR "${commands_file}: no compile command")
endif()
set(include_dirs "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON command GET "${commands}" ${i} command)
  # The consumer's own files and the prefix may lie below the source tree (a build directory
  # inside the clone); anything else there must not be named.
  string(REPLACE "${WORK}" "" stripped "${command}")
  string(REPLACE "${PREFIX}" "" stripped "${stripped}")
  string(FIND "${stripped}" "${SOURCE_DIR}/" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the consumer's compile names the source tree:\n${command}")
  endif()
  separate_arguments(args UNIX_COMMAND "${command}")
  set(next_is_dir OFF)
  foreach(arg ${args})
    if(next_is_dir)
      list(APPEND include_dirs "${arg}")
      set(next_is_dir OFF)
    elseif(arg MATCHES "^-(I|isystem|iquote|idirafter)$")
      set(next_is_dir ON)
    elseif(arg MATCHES "^-(I|isystem|iquote|idirafter)(.+)$")
      list(APPEND include_dirs "${CMAKE_MATCH_2}")
    endif()
  endforeach()
endforeach()
if(NOT include_dirs)
  message(FATAL_ERROR "the consumer's compile has no include path for <sdre/sdre.h>")
endif()
foreach(dir ${include_dirs})
  sdre_expect_same_dir("include path of the consumer" "${dir}" "${PREFIX}/${INCLUDEDIR}")
endforeach()

# It runs and prints the README's gain and the version.
set(program ${WORK}/build/sdre-demo)
if(NOT EXISTS ${program})
  set(program ${WORK}/build/Release/sdre-demo)
endif()
sdre_run(out ${WORK} ${program})
sdre_expected_demo_output(expected ${VERSION})
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "sdre-demo printed\n${out}\nexpected\n${expected}")
endif()
message("CMake consumer against ${PREFIX}:\n${out}")
