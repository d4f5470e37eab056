# PowerPC 750 (the DS1103's CPU class) with GCC and glibc, run under QEMU user mode.
# The 750 has an IEEE double FPU with fused multiply-add but no fsqrt: -mcpu=750 makes GCC call
# the library sqrt, and `qemu-ppc -cpu 750` traps on fsqrt, as the board would.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR powerpc)

set(SDRE_CROSS_PREFIX powerpc-linux-gnu- CACHE STRING "Cross tool prefix")
set(SDRE_CROSS_SYSROOT /usr/powerpc-linux-gnu CACHE PATH "Target libraries and headers")
set(CMAKE_C_COMPILER ${SDRE_CROSS_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${SDRE_CROSS_PREFIX}g++)
set(CMAKE_AR ${SDRE_CROSS_PREFIX}ar CACHE FILEPATH "Archiver")
set(CMAKE_RANLIB ${SDRE_CROSS_PREFIX}ranlib CACHE FILEPATH "Ranlib")
set(CMAKE_OBJDUMP ${SDRE_CROSS_PREFIX}objdump CACHE FILEPATH "Disassembler")
set(CMAKE_NM ${SDRE_CROSS_PREFIX}nm CACHE FILEPATH "Symbol lister")
set(CMAKE_SIZE ${SDRE_CROSS_PREFIX}size CACHE FILEPATH "Section sizes")

# The 750 has no fsqrt: the core's square root is its own portable one (firmware/sdre_sqrt.h,
# exact to the bit against the C library, half of glibc's software sqrt; docs/wcet.md).
# Position-dependent code (-fno-pie, linked -no-pie), as the board's absolutely linked application
# is built: the footprint and the worst-tick bound (tools/wcet) measure the same instructions, with
# no GOT loads.
set(CMAKE_C_FLAGS_INIT "-mcpu=750 -mhard-float -DSDRE_PORTABLE_SQRT -fno-pie")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=750 -mhard-float -DSDRE_PORTABLE_SQRT -fno-pie")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-no-pie")
# -O2 for Release: the core must fit the board's 64 KiB text budget (tools/footprint); -O3's
# inlining and unrolling cost about a tenth more text for little speed on the 750. Floating-point
# results are the same (no contraction, no fast-math at either level).
# (A cache entry: CMake's GNU module appends -O3 to the *_INIT flags.)
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags of the PowerPC core")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags of the PowerPC tests")

# Dynamic glibc from the cross sysroot; -L tells QEMU where the target's ld.so and libc live.
find_program(SDRE_QEMU_PPC NAMES qemu-ppc qemu-ppc-static)
if(NOT SDRE_QEMU_PPC)
  set(SDRE_QEMU_PPC qemu-ppc)
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR ${SDRE_QEMU_PPC};-cpu;750;-L;${SDRE_CROSS_SYSROOT})

set(CMAKE_FIND_ROOT_PATH ${SDRE_CROSS_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Host .pc files (the host's cmocka) must not leak into the target build.
set(ENV{PKG_CONFIG_LIBDIR} ${SDRE_CROSS_SYSROOT}/lib/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# libm by name, so the driver picks the multilib that matches the flags above.
set(SDRE_LIBM m CACHE STRING "Math library of the target")

# What the project's cross pieces need to know (cmake/targets.cmake, cmake/cmocka_cross.cmake).
set(SDRE_TARGET_NAME ppc750)
set(SDRE_TARGET_HAS_OS ON)
# cmocka_cross and the test runtime must exist before tests/ is configured: right after project().
set(CMAKE_PROJECT_sdre_hydraulic_INCLUDE ${CMAKE_CURRENT_LIST_DIR}/../cross_project_include.cmake)
