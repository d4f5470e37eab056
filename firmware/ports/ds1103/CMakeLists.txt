# DS1103 port (docs/ds1103.md): the HAL backend and the real-time program on dSPACE RTLib1103.
#
# -DDS1103_RTLIB_DIR=<dirs>  build against dSPACE's RTLib1103 (the directories holding brtenv.h
#                            and the headers it includes; a ;-list is fine). Needs a compiler
#                            that takes dSPACE's headers (Microtec's, through a toolchain file).
# otherwise, on host builds  build against the RTLib1103 test double in rtlib_double/ here.
set(DS1103_RTLIB_DIR "" CACHE STRING
    "Include directories of dSPACE RTLib1103 (brtenv.h); empty: the test double")
set(DS1103_RTLIB_LIBS "" CACHE STRING
    "RTLib1103 libraries and linker options for the sdre_ds1103 program; empty: no link")

set(SDRE_DS1103_PORT_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(_ds1103_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/sdre_ds1103_port.c
  ${CMAKE_CURRENT_SOURCE_DIR}/sdre_ds1103_program.c)

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(_ds1103_flags ${SDRE_STRICT_C_FLAGS} -Wdeclaration-after-statement)
else()
  set(_ds1103_flags "")
endif()

if(DS1103_RTLIB_DIR)
  set(_ds1103_rtlib_includes ${DS1103_RTLIB_DIR})
  # brtenv.h picks the board from this macro; dSPACE's make files define it the same way.
  set(_ds1103_rtlib_defs _DS1103)
  set(_ds1103_flags "")  # dSPACE's headers are not written for our warning set
elseif(SDRE_HOST_BUILD)
  set(_ds1103_double_dir ${CMAKE_CURRENT_SOURCE_DIR}/rtlib_double)
  add_subdirectory(rtlib_double)
  set(_ds1103_rtlib_includes ${_ds1103_double_dir})
  set(_ds1103_rtlib_defs "")
else()
  message(STATUS "DS1103 port skipped: set DS1103_RTLIB_DIR to build it against RTLib1103")
  return()
endif()

add_library(sdre_port_ds1103 STATIC ${_ds1103_sources})
target_include_directories(sdre_port_ds1103 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${SDRE_CORE_INCLUDE_DIRS}
                                                   ${_ds1103_rtlib_includes})
target_compile_definitions(sdre_port_ds1103 PUBLIC ${_ds1103_rtlib_defs})
target_compile_options(sdre_port_ds1103 PRIVATE ${_ds1103_flags})
# The program runs the commissioning excitation (sdre_excitation.h).
target_link_libraries(sdre_port_ds1103 PUBLIC sdre_excitation)

if(NOT DS1103_RTLIB_DIR AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # The Microtec compiler is conservative: the port's own sources must also be C90 without
  # extensions. The core's headers are C99 (stdbool, stdint), so they are included as system
  # headers here; the port's code is what this checks.
  add_library(sdre_port_ds1103_c90 OBJECT ${_ds1103_sources}
                                          ${CMAKE_CURRENT_SOURCE_DIR}/sdre_ds1103_main.c)
  set_target_properties(sdre_port_ds1103_c90 PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  target_include_directories(sdre_port_ds1103_c90 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(sdre_port_ds1103_c90 SYSTEM PRIVATE
                             ${SDRE_CORE_INCLUDE_DIRS} ${_ds1103_rtlib_includes})
  target_compile_options(sdre_port_ds1103_c90 PRIVATE ${_ds1103_flags} -pedantic-errors)
endif()

# The whole program. With the test double it links but is not run (its background loop never
# ends); with RTLib it needs DS1103_RTLIB_LIBS.
if(TARGET sdre_core AND (NOT DS1103_RTLIB_DIR OR DS1103_RTLIB_LIBS))
  add_executable(sdre_ds1103 ${CMAKE_CURRENT_SOURCE_DIR}/sdre_ds1103_main.c)
  target_compile_options(sdre_ds1103 PRIVATE ${_ds1103_flags})
  if(DS1103_RTLIB_DIR)
    target_link_libraries(sdre_ds1103 PRIVATE sdre_port_ds1103 sdre_core ${DS1103_RTLIB_LIBS})
  else()
    target_link_libraries(sdre_ds1103 PRIVATE sdre_port_ds1103 sdre_core sdre_rtlib1103_double)
  endif()
endif()
