# The installed tree, used from outside the build (docs/install.md): `cmake --install` into a
# fresh prefix, then a CMake consumer and a pkg-config consumer that can see only that prefix.
# The install runs once (fixture sdre_installed) into tests/install/work/staging and is then
# moved to tests/install/work/prefix: anything that still points at the place it was installed
# to, at the source tree or at the build tree breaks the consumers.
include(GNUInstallDirs)

set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_prefix ${_work}/prefix)
# An instrumented build (SDRE_SANITIZE) installs an instrumented library: its consumers compile
# and link with the same sanitizer flags.
string(JOIN " " _strict_c_flags ${SDRE_STRICT_C_FLAGS} ${SDRE_SANITIZER_FLAGS})
string(JOIN " " _sanitizer_flags ${SDRE_SANITIZER_FLAGS})

add_test(NAME install.setup
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONFIG=$<CONFIG>
                 -DWORK=${_work} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_setup.cmake)
set_tests_properties(install.setup PROPERTIES FIXTURES_SETUP sdre_installed)

# Exactly the expected files, nothing pointing back at this machine's trees, the tools run.
add_test(NAME install.manifest
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBINARY_DIR=${PROJECT_BINARY_DIR} -DCONFIG=$<CONFIG>
                 -DHAVE_BENCH=$<TARGET_EXISTS:sdre-bench> -DVERSION=${PROJECT_VERSION}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DBINDIR=${CMAKE_INSTALL_BINDIR} -DDATAROOTDIR=${CMAKE_INSTALL_DATAROOTDIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_manifest.cmake)

# find_package(sdre): what the imported target carries, and the version policy.
add_test(NAME install.cmake_package
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DWORK=${_work}/probe
                 -DPROBE=${CMAKE_CURRENT_SOURCE_DIR}/probe "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DVERSION=${PROJECT_VERSION}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_package.cmake)

# The consumer of docs/install.md, built with CMake and the core's strict warning flags.
add_test(NAME install.cmake_consumer
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DWORK=${_work}/cmake-consumer
                 -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DC_COMPILER=${CMAKE_C_COMPILER} "-DC_FLAGS=${_strict_c_flags}"
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_consumer.cmake)
set_tests_properties(install.manifest install.cmake_package install.cmake_consumer PROPERTIES
                     FIXTURES_REQUIRED sdre_installed TIMEOUT 300)

# The same main.c, built with the compiler line of docs/install.md and pkg-config.
find_program(SDRE_PKG_CONFIG_PROGRAM pkg-config)
if(SDRE_PKG_CONFIG_PROGRAM)
  add_test(NAME install.pkgconfig_consumer
           COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DWORK=${_work}/pkgconfig-consumer
                   -DMAIN=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.c
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/install.md -DVERSION=${PROJECT_VERSION}
                   "-DEXTRA_C_FLAGS=${_sanitizer_flags}"
                   -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/pkgconfig_consumer.cmake)
  set_tests_properties(install.pkgconfig_consumer PROPERTIES
                       FIXTURES_REQUIRED sdre_installed TIMEOUT 300)
elseif(SDRE_REQUIRE_ALL_TESTS)
  message(FATAL_ERROR "install tests: pkg-config not found")
else()
  message(WARNING "install tests: pkg-config not found; install.pkgconfig_consumer not registered")
endif()

# docs/install.md shows the consumer's files verbatim.
set(_consumer_files ${CMAKE_CURRENT_SOURCE_DIR}/consumer/CMakeLists.txt
                    ${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.c)
add_test(NAME install.doc_shows_consumer
         COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/install.md
                 "-DFILES=${_consumer_files}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_shows.cmake)

# --version of the tools in the build tree: exactly "<tool> <project version>", exit status 0.
# sdre-bench exists only with LAPACKE (tools/bench); without it the test reports a skip.
add_test(NAME install.gain_version
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:sdre-gain> -DNAME=sdre-gain
                 -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
add_test(NAME install.bench_version
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<$<TARGET_EXISTS:sdre-bench>:$<TARGET_FILE:sdre-bench>>
                 -DNAME=sdre-bench -DVERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
set_tests_properties(install.bench_version PROPERTIES
                     SKIP_REGULAR_EXPRESSION "sdre-bench is not part of this build")
foreach(_tool sdre-identify sdre-twr)
  string(REPLACE "sdre-" "" _short ${_tool})
  add_test(NAME install.${_short}_version
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<$<TARGET_EXISTS:${_tool}>:$<TARGET_FILE:${_tool}>>
                   -DNAME=${_tool} -DVERSION=${PROJECT_VERSION}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
  set_tests_properties(install.${_short}_version PROPERTIES
                       SKIP_REGULAR_EXPRESSION "${_tool} is not part of this build")
endforeach()
