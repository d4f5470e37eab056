# sdre-twr: iterative drive correction over sdre-sil's run (in-process), with Eigen's FFT
# (docs/drive-correction.md).
include(${PROJECT_SOURCE_DIR}/tools/common/sdre_host_numerics.cmake)
if(NOT SDRE_EIGEN3_FOUND)
  if(SDRE_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "sdre-twr: Eigen3 not found (Debian: libeigen3-dev)")
  endif()
  message(WARNING "sdre-twr: Eigen3 not found (Debian: libeigen3-dev); not built")
  return()
endif()
# The correction on its own: the tool and its unit test link it.
add_library(sdre_twr_correction STATIC ${CMAKE_CURRENT_SOURCE_DIR}/sdre_twr_correction.cpp)
target_include_directories(sdre_twr_correction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdre_twr_correction PUBLIC Eigen3::Eigen)
target_compile_options(sdre_twr_correction PRIVATE ${SDRE_HOST_CXX_FLAGS} -Werror)

add_executable(sdre-twr ${CMAKE_CURRENT_SOURCE_DIR}/sdre_twr.cpp)
# sdre_sil_tool (host_sim/, read after tools/): the option parser and the run.
target_link_libraries(sdre-twr PRIVATE sdre_twr_correction sdre_sil_tool)
target_compile_options(sdre-twr PRIVATE ${SDRE_HOST_CXX_FLAGS} -Werror)
