# What find_package(sdre) gives a consumer, checked against the prefix it must come from, and the
# version policy (SameMajorVersion).
# -DSDRE_PROBE_PREFIX= -DSDRE_PROBE_VERSION= -DSDRE_PROBE_LIBDIR= -DSDRE_PROBE_INCLUDEDIR=
cmake_minimum_required(VERSION 3.20)
project(sdre_probe LANGUAGES C)

function(expect what actual expected)
  if(NOT "${actual}" STREQUAL "${expected}")
    message(FATAL_ERROR "${what}: [${actual}], expected [${expected}]")
  endif()
endfunction()
function(expect_path what actual expected)
  file(REAL_PATH "${actual}" real_actual)
  file(REAL_PATH "${expected}" real_expected)
  expect("${what}" "${real_actual}" "${real_expected}")
endfunction()

find_package(sdre CONFIG REQUIRED)
expect_path("sdre_DIR" "${sdre_DIR}" "${SDRE_PROBE_PREFIX}/${SDRE_PROBE_LIBDIR}/cmake/sdre")
expect("sdre_VERSION" "${sdre_VERSION}" "${SDRE_PROBE_VERSION}")
if(NOT TARGET sdre::core)
  message(FATAL_ERROR "find_package(sdre) gave no target sdre::core")
endif()
get_target_property(type sdre::core TYPE)
expect("sdre::core TYPE" "${type}" STATIC_LIBRARY)
get_target_property(includes sdre::core INTERFACE_INCLUDE_DIRECTORIES)
list(LENGTH includes n)
expect("number of include directories of sdre::core" "${n}" 1)
expect_path("include directory of sdre::core" "${includes}"
            "${SDRE_PROBE_PREFIX}/${SDRE_PROBE_INCLUDEDIR}")
# libm by name: the consumer's toolchain finds it, not a path of the machine that built sdre.
get_target_property(links sdre::core INTERFACE_LINK_LIBRARIES)
expect("link interface of sdre::core" "${links}" "m")
get_target_property(configs sdre::core IMPORTED_CONFIGURATIONS)
foreach(config ${configs})
  get_target_property(location sdre::core IMPORTED_LOCATION_${config})
  expect_path("library of sdre::core (${config})" "${location}"
              "${SDRE_PROBE_PREFIX}/${SDRE_PROBE_LIBDIR}/libsdre_core.a")
endforeach()

# SameMajorVersion: any request of the same major up to the installed version is compatible;
# a newer minor or another major is not.
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _ "${SDRE_PROBE_VERSION}")
set(major ${CMAKE_MATCH_1})
math(EXPR next_minor "${CMAKE_MATCH_2} + 1")
math(EXPR next_major "${major} + 1")
foreach(request ${SDRE_PROBE_VERSION} ${major}.0)
  find_package(sdre ${request} CONFIG QUIET)
  expect("find_package(sdre ${request}) found" "${sdre_FOUND}" 1)
endforeach()
find_package(sdre ${SDRE_PROBE_VERSION} EXACT CONFIG QUIET)
expect("find_package(sdre ${SDRE_PROBE_VERSION} EXACT) found" "${sdre_FOUND}" 1)
foreach(request ${major}.${next_minor} ${next_major}.0)
  find_package(sdre ${request} CONFIG QUIET)
  expect("find_package(sdre ${request}) found" "${sdre_FOUND}" 0)
endforeach()
if(major GREATER 0)
  math(EXPR previous_major "${major} - 1")
  find_package(sdre ${previous_major}.0 CONFIG QUIET)
  expect("find_package(sdre ${previous_major}.0) found" "${sdre_FOUND}" 0)
endif()
message(STATUS "sdre::core from ${SDRE_PROBE_PREFIX}: include ${includes}, links ${links}, "
               "version policy SameMajorVersion")
