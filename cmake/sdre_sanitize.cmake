# AddressSanitizer + UBSan (SDRE_SANITIZE, preset asan) and libFuzzer (SDRE_FUZZ, preset fuzz),
# included by the top-level CMakeLists.txt before any target exists, so the flags reach every C
# and C++ compile and link of the tree. docs/fuzzing.md.
#
# Set here for the test CMake files:
#   SDRE_SANITIZER_FLAGS     the compile and link flags (empty when neither option is on), for
#                            builds outside CMake's targets (child projects, mkoctfile)
#   SDRE_SANITIZER_PRELOAD   the sanitizer runtimes, for LD_PRELOAD into a host program that is
#                            not instrumented but loads instrumented code (octave-cli + MEX)
#   SDRE_SANITIZER_ENV       ASAN_OPTIONS / UBSAN_OPTIONS for such tests
set(SDRE_SANITIZER_FLAGS "")
set(SDRE_SANITIZER_PRELOAD "")
set(SDRE_SANITIZER_ENV "")
if(NOT SDRE_SANITIZE AND NOT SDRE_FUZZ)
  return()
endif()
if(CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "SDRE_SANITIZE / SDRE_FUZZ are host builds (presets asan, fuzz)")
endif()

# No recovery: the first finding aborts the program, so a test cannot pass over it.
set(SDRE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
if(SDRE_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SDRE_FUZZ needs clang (libFuzzer): configure with the preset fuzz "
                        "(CMAKE_C_COMPILER=clang), not ${CMAKE_C_COMPILER_ID}")
  endif()
  # Coverage instrumentation for libFuzzer in every object; only the fuzz targets link its
  # driver (-fsanitize=fuzzer, tests/fuzz), so the tree's own programs keep their main().
  set(SDRE_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link)
  add_compile_options(${SDRE_FUZZ_COMPILE_FLAGS})
elseif(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SDRE_SANITIZE needs gcc or clang, not ${CMAKE_C_COMPILER_ID}")
endif()
add_compile_options(${SDRE_SANITIZER_FLAGS})
add_link_options(${SDRE_SANITIZER_FLAGS})

# The shared runtimes gcc links (clang links static ones into executables: nothing to preload
# for them, and a MEX built by clang is not part of the fuzz preset's tests).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  foreach(lib libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=${lib}
                    OUTPUT_VARIABLE _path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${_path}" OR NOT EXISTS "${_path}")
      message(FATAL_ERROR "SDRE_SANITIZE: ${CMAKE_C_COMPILER} has no ${lib} (Debian: libasan8, "
                          "libubsan1)")
    endif()
    file(REAL_PATH "${_path}" _path)
    list(APPEND SDRE_SANITIZER_PRELOAD "${_path}")
  endforeach()
  string(JOIN ":" SDRE_SANITIZER_PRELOAD ${SDRE_SANITIZER_PRELOAD})
endif()
# An interpreter that loads instrumented code is not instrumented itself: its own allocations
# are not ours to judge at exit (leak check off), everything else aborts on the first finding.
set(SDRE_SANITIZER_ENV
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:halt_on_error=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
message(STATUS "Sanitizers: ${SDRE_SANITIZER_FLAGS} ${SDRE_FUZZ_COMPILE_FLAGS}")
