# sdre-check-gains: gains against the reference, or a target's against the host's (tests only;
# not installed). Cross builds compile it with the host's compiler (tests/target).
add_executable(sdre-check-gains ${CMAKE_CURRENT_SOURCE_DIR}/sdre_check_gains.c)
target_link_libraries(sdre-check-gains PRIVATE sdre_reference sdre_core)
target_compile_options(sdre-check-gains PRIVATE ${SDRE_STRICT_C_FLAGS})
