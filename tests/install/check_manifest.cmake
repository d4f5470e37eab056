# The installed tree holds exactly: the core library and its public headers (identical to the
# source and generated ones), the CMake package, the pkg-config file, the host tools of this
# build, the docs. Its text files name no path of this machine, and the installed tools run.
# -DPREFIX= -DSOURCE_DIR= -DBINARY_DIR= -DCONFIG= -DHAVE_BENCH= -DVERSION=
# -DLIBDIR= -DINCLUDEDIR= -DBINDIR= -DDATAROOTDIR=
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/install_common.cmake)

# Expected: from the layout in docs/install.md and the source tree's header and doc files.
set(expected "")
file(GLOB source_headers RELATIVE ${SOURCE_DIR}/include/sdre ${SOURCE_DIR}/include/sdre/*.h)
foreach(name ${source_headers} sdre_version.h)
  list(APPEND expected ${INCLUDEDIR}/sdre/${name})
endforeach()
if(CONFIG)
  string(TOLOWER "${CONFIG}" config_suffix)
else()
  set(config_suffix noconfig)
endif()
list(APPEND expected
  ${LIBDIR}/libsdre_core.a
  ${LIBDIR}/libsdre_protocol.a
  ${LIBDIR}/libsdre_excitation.a
  ${LIBDIR}/cmake/sdre/sdreConfig.cmake
  ${LIBDIR}/cmake/sdre/sdreConfigVersion.cmake
  ${LIBDIR}/cmake/sdre/sdreTargets.cmake
  ${LIBDIR}/cmake/sdre/sdreTargets-${config_suffix}.cmake
  ${LIBDIR}/pkgconfig/sdre.pc
  ${BINDIR}/sdre-gain
  ${BINDIR}/sdre-sil
  ${DATAROOTDIR}/doc/sdre/README.md)
if(HAVE_BENCH)
  list(APPEND expected ${BINDIR}/sdre-bench)
endif()
file(GLOB docs RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/docs/*.md)
file(GLOB_RECURSE images RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/docs/img/*)
foreach(doc ${docs} ${images})
  list(APPEND expected ${DATAROOTDIR}/doc/sdre/${doc})
endforeach()
list(SORT expected)

file(GLOB_RECURSE installed LIST_DIRECTORIES false RELATIVE ${PREFIX} ${PREFIX}/*)
list(SORT installed)
set(missing ${expected})
list(REMOVE_ITEM missing ${installed})
set(unexpected ${installed})
list(REMOVE_ITEM unexpected ${expected})
if(missing OR unexpected)
  string(REPLACE ";" "\n  " missing "${missing}")
  string(REPLACE ";" "\n  " unexpected "${unexpected}")
  message(FATAL_ERROR "installed tree ${PREFIX}\n"
                      "missing:\n  ${missing}\nunexpected:\n  ${unexpected}")
endif()
list(LENGTH installed count)
message("${count} files, as expected")

# Headers: the repository's and the generated version header, unchanged.
foreach(name ${source_headers})
  sdre_run(out ${PREFIX} ${CMAKE_COMMAND} -E compare_files ${SOURCE_DIR}/include/sdre/${name}
           ${PREFIX}/${INCLUDEDIR}/sdre/${name})
endforeach()
sdre_run(out ${PREFIX} ${CMAKE_COMMAND} -E compare_files
         ${BINARY_DIR}/include/sdre/sdre_version.h ${PREFIX}/${INCLUDEDIR}/sdre/sdre_version.h)

# The package files are relocatable: no source, build or library path of this machine (the
# prefix itself lies inside the build tree, so its path must not appear either).
file(GLOB package_files ${PREFIX}/${LIBDIR}/cmake/sdre/*.cmake ${PREFIX}/${LIBDIR}/pkgconfig/*.pc)
foreach(file ${package_files})
  file(READ ${file} text)
  foreach(forbidden ${SOURCE_DIR} ${BINARY_DIR} "/libm." "/usr/lib")
    string(FIND "${text}" "${forbidden}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} contains ${forbidden}")
    endif()
  endforeach()
endforeach()

# The installed tools run from the moved tree.
set(tools sdre-gain)
if(HAVE_BENCH)
  list(APPEND tools sdre-bench)
endif()
foreach(tool ${tools})
  sdre_run(out ${PREFIX} ${PREFIX}/${BINDIR}/${tool} --version)
  if(NOT out STREQUAL "${tool} ${VERSION}\n")
    message(FATAL_ERROR "installed ${tool} --version printed [${out}]")
  endif()
endforeach()
sdre_run(out ${PREFIX} ${PREFIX}/${BINDIR}/sdre-sil --help)
message("installed tools run: ${tools} sdre-sil")
