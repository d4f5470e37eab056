# Helpers of the install tests (cmake -P scripts).

# Runs a command (arguments after WORKING_DIRECTORY dir) and stops the test when it fails;
# its standard output lands in out_var.
function(sdre_run out_var dir)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "0")
    string(JOIN " " cmd ${ARGN})
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# Stops the test unless `path` is the directory `expected` (both resolved: symlinks, "..").
function(sdre_expect_same_dir what path expected)
  file(REAL_PATH "${path}" real_path)
  file(REAL_PATH "${expected}" real_expected)
  if(NOT real_path STREQUAL real_expected)
    message(FATAL_ERROR "${what}: ${path} is not ${expected}")
  endif()
endfunction()

# What a consumer prints: the version, then the README's gain (README.md, "Using the core").
function(sdre_expected_demo_output out_var version)
  set(${out_var} "sdre ${version}\nK = [-0.24375 1000 1.9307e-07 0.0044131 1.0516]\n"
      PARENT_SCOPE)
endfunction()

# Nothing from the environment may add search paths to the consumers' builds.
function(sdre_clear_search_environment)
  foreach(var CMAKE_PREFIX_PATH CMAKE_INCLUDE_PATH CMAKE_LIBRARY_PATH sdre_DIR sdre_ROOT
              SDRE_ROOT CPATH C_INCLUDE_PATH LIBRARY_PATH PKG_CONFIG_PATH PKG_CONFIG_LIBDIR
              PKG_CONFIG_SYSROOT_DIR CFLAGS LDFLAGS DESTDIR)
    unset(ENV{${var}})
  endforeach()
endfunction()
