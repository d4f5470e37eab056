# Configures tests/install/probe against the installed prefix only (see its CMakeLists.txt).
# -DPREFIX= -DWORK= -DPROBE= -DGENERATOR= -DC_COMPILER= -DVERSION= -DLIBDIR= -DINCLUDEDIR=
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/install_common.cmake)
sdre_clear_search_environment()
file(REMOVE_RECURSE ${WORK})
sdre_run(out ${PROBE} ${CMAKE_COMMAND} -S ${PROBE} -B ${WORK} -G ${GENERATOR}
         -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_PREFIX_PATH=${PREFIX}
         -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
         -DSDRE_PROBE_PREFIX=${PREFIX} -DSDRE_PROBE_VERSION=${VERSION}
         -DSDRE_PROBE_LIBDIR=${LIBDIR} -DSDRE_PROBE_INCLUDEDIR=${INCLUDEDIR})
message("${out}")
