# Board ports. The DS1103 port builds on the host against RTLib test doubles (the board itself
# needs dSPACE's compiler); the Cortex-M7 image is built by the cortex-m7 cross configuration.
# With -DDS1103_RTLIB_DIR (dSPACE toolchain) the port builds against the real RTLib.
if(SDRE_HOST_BUILD OR DS1103_RTLIB_DIR)
  add_subdirectory(ds1103)
endif()
if(SDRE_TARGET_NAME STREQUAL "cortex-m7")
  add_subdirectory(cortex_m7)
endif()
