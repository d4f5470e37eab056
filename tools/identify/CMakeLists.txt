# sdre-identify: the model's parameters from a commissioning log, least squares on LAPACK
# (docs/identification.md). Built when LAPACKE is found.
include(${PROJECT_SOURCE_DIR}/tools/common/sdre_host_numerics.cmake)
if(NOT SDRE_LAPACKE_FOUND)
  message(STATUS "sdre-identify: LAPACKE not found, not built")
  return()
endif()
add_executable(sdre-identify ${CMAKE_CURRENT_SOURCE_DIR}/sdre_identify_main.c)
target_link_libraries(sdre-identify PRIVATE sdre_core sdre_tools_csv sdre_tools_cli sdre_lapacke m)
target_compile_options(sdre-identify PRIVATE ${SDRE_STRICT_C_FLAGS})

# ctests of the commissioning path (tests/tools/identify), registered here, where the tool is
# known to exist: plants +/-30 % off the paper's (each parameter, all together), logs that must
# be refused (exit 2), and tools/commission end to end with its tolerances (--check).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND OR NOT SDRE_HOST_BUILD)
  return()
endif()
set(_id_check ${PROJECT_SOURCE_DIR}/tests/tools/identify/check_identification.py)
foreach(set each_high each_low all_high all_low mixed bad_logs)
  add_test(NAME identification.${set}
           COMMAND ${Python3_EXECUTABLE} ${_id_check} ${set} $<TARGET_FILE:sdre-sil>
                   $<TARGET_FILE:sdre-identify> ${CMAKE_CURRENT_BINARY_DIR}/check_${set})
  set_tests_properties(identification.${set} PROPERTIES TIMEOUT 600)
endforeach()
add_test(NAME identification.commission_m700_beta6e8
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/commission --check
                 --plant-param m=700 --plant-param beta=6e8
                 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/commission_m700_beta6e8
                 --bin $<TARGET_FILE_DIR:sdre-identify>)
add_test(NAME identification.commission_all_low
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/commission --check --no-plot
                 --plant-param m=308.7 --plant-param sigma=16488.5 --plant-param Fc=665
                 --plant-param beta=7e8 --plant-param kqp=4.305e-7 --plant-param kqn=4.102e-7
                 --plant-param vep=0.301 --plant-param ven=-0.147 --plant-param ke=0.343
                 --plant-param wn=106.61 --plant-param zeta=0.49 --seed 5
                 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/commission_all_low
                 --bin $<TARGET_FILE_DIR:sdre-identify>)
set_tests_properties(identification.commission_m700_beta6e8 identification.commission_all_low
                     PROPERTIES TIMEOUT 600)
