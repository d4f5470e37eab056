# sdre-bench: time per gain of the core against LAPACK (not a test: no timing assertion).
include(${PROJECT_SOURCE_DIR}/tools/common/sdre_host_numerics.cmake)
if(NOT SDRE_LAPACKE_FOUND)
  message(WARNING "sdre-bench: LAPACKE not found; not built")
  return()
endif()
add_executable(sdre-bench ${CMAKE_CURRENT_SOURCE_DIR}/sdre_bench.cpp)
# sdre_host_sim: the simulated rig whose readings the tick-cost section replays.
target_link_libraries(sdre-bench PRIVATE sdre_core sdre_reference sdre_lapack_reference
                                         sdre_host_sim)
target_compile_options(sdre-bench PRIVATE ${SDRE_HOST_CXX_FLAGS})
target_compile_definitions(sdre-bench PRIVATE
  SDRE_BENCH_DEFAULT_REFERENCE_DIR="${SDRE_REFERENCE_DIR}")
# Smoke test: it runs and reads the data; a tiny repeat count, no timing assertion.
add_test(NAME bench_smoke COMMAND sdre-bench --repeat 2 ${SDRE_REFERENCE_DIR})
