# Fixture of the install tests: `cmake --install BUILD_DIR --prefix WORK/staging`, then the tree
# is moved to WORK/prefix, so that a path to the place it was installed to no longer resolves.
# -DBUILD_DIR= -DCONFIG= -DWORK=
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/install_common.cmake)
sdre_clear_search_environment()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(config_args "")
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()
sdre_run(out ${WORK}
         ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/staging ${config_args})
message("${out}")
file(RENAME ${WORK}/staging ${WORK}/prefix)
message("moved ${WORK}/staging to ${WORK}/prefix")
