# The MATLAB/Octave bridge: MEX gateways sdre_gain and sdre_sil over the unchanged core, built
# with Octave's mkoctfile --mex into ${CMAKE_BINARY_DIR}/octave (docs/octave.md; MATLAB's mex
# builds the same sources).
find_program(SDRE_MKOCTFILE NAMES mkoctfile DOC "Octave's mkoctfile, for the MEX gateways")
if(NOT SDRE_MKOCTFILE)
  if(SDRE_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "mkoctfile not found (Debian: liboctave-dev): the Octave bridge "
                        "(sdre_octave) and its tests cannot be built")
  endif()
  message(WARNING "mkoctfile not found (Debian: liboctave-dev): the Octave bridge "
                  "(sdre_octave) is skipped")
  return()
endif()

# The gateways are shared objects, so every library they link is compiled position
# independent. host_sim is read after tools/: set it once the whole tree is read (the target
# names are literal: a deferred call expands variables in the top directory's scope).
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL set_target_properties
  sdre_core sdre_protocol sdre_excitation sdre_tools_csv sdre_tools_cli sdre_host_sim
  sdre_sil_tool PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(_out ${CMAKE_BINARY_DIR}/octave)
# Link order of the static libraries: users before what they use.
set(_libs sdre_sil_tool sdre_host_sim sdre_tools_cli sdre_tools_csv sdre_protocol sdre_excitation
          sdre_core)
set(_lib_files "")
foreach(lib ${_libs})
  list(APPEND _lib_files $<TARGET_FILE:${lib}>)
endforeach()
# The gateways compile with the project's warning contract; mkoctfile takes CFLAGS from the
# environment (and adds its own -fPIC and include directories).
# (SDRE_SANITIZE: the gateways are instrumented like the libraries they link.)
string(REPLACE ";" " " _cflags "-O2 -std=c99 ${SDRE_STRICT_C_FLAGS} ${SDRE_SANITIZER_FLAGS}")
set(_includes "-I$<JOIN:$<TARGET_PROPERTY:sdre_sil_tool,INCLUDE_DIRECTORIES>,;-I>")

set(_mex_files "")
foreach(gateway sdre_gain sdre_sil)
  set(_sources ${CMAKE_CURRENT_SOURCE_DIR}/${gateway}_mex.c
               ${CMAKE_CURRENT_SOURCE_DIR}/sdre_mex_args.c)
  add_custom_command(
    OUTPUT ${_out}/${gateway}.mex
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_out}
    COMMAND ${CMAKE_COMMAND} -E env "CFLAGS=${_cflags}"
            ${SDRE_MKOCTFILE} --mex -o ${_out}/${gateway}.mex
            -I${CMAKE_CURRENT_SOURCE_DIR} "${_includes}" ${_sources} ${_lib_files} -lm
    DEPENDS ${_sources} ${CMAKE_CURRENT_SOURCE_DIR}/sdre_mex_args.h ${_libs}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "MEX gateway ${gateway} (mkoctfile --mex)"
    COMMAND_EXPAND_LISTS
    VERBATIM)
  list(APPEND _mex_files ${_out}/${gateway}.mex)
  # help sdre_gain / help sdre_sil: the .m beside the .mex holds the help text only.
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/${gateway}.m ${_out}/${gateway}.m COPYONLY)
endforeach()
add_custom_target(sdre_octave ALL DEPENDS ${_mex_files})
