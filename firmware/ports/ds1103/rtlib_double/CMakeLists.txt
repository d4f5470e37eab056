# Test double of dSPACE RTLib1103 (brtenv.h + a simulation), for host builds of the DS1103 port.
add_library(sdre_rtlib1103_double STATIC ${CMAKE_CURRENT_LIST_DIR}/rtlib_double.c)
target_include_directories(sdre_rtlib1103_double PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_compile_options(sdre_rtlib1103_double PRIVATE ${SDRE_STRICT_C_FLAGS})
