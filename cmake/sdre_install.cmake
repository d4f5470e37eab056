# cmake --install: the core (libsdre_core.a, libsdre_protocol.a, libsdre_excitation.a,
# include/sdre/*.h), a CMake package (find_package(sdre) -> sdre::core, sdre::protocol,
# sdre::excitation), a pkg-config file (sdre.pc), the host tools and the docs (docs/install.md).
# Included at the end of the top-level CMakeLists.txt, when every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SDRE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sdre)
set(SDRE_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# share/doc/sdre, not GNUInstallDirs' DOCDIR (share/doc/sdre_hydraulic): the package is "sdre".
set(SDRE_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/sdre)

# The same name in the build tree (add_subdirectory, FetchContent) as in the installed package.
# The reference generator's test protocols and the commissioning excitation are libraries of
# their own beside the core (a board links them when it runs them; the core's text budget is the
# tick's): sdre::protocol and sdre::excitation, each using sdre::core.
set_property(TARGET sdre_core PROPERTY EXPORT_NAME core)
set_property(TARGET sdre_protocol PROPERTY EXPORT_NAME protocol)
set_property(TARGET sdre_excitation PROPERTY EXPORT_NAME excitation)
foreach(_lib core protocol excitation)
  if(NOT TARGET sdre::${_lib})
    add_library(sdre::${_lib} ALIAS sdre_${_lib})
  endif()
endforeach()

# Core: library and public headers (the generated sdre_version.h beside the others). Installed
# consumers write #include <sdre/sdre.h>; the headers include each other as "sdre_status.h",
# which the compiler finds beside the including header.
install(TARGETS sdre_core sdre_protocol sdre_excitation EXPORT sdreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT core
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(GLOB _sdre_public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/sdre/*.h)
install(FILES ${_sdre_public_headers} ${PROJECT_BINARY_DIR}/include/sdre/sdre_version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sdre COMPONENT core)

# CMake package. SameMajorVersion: a release may only break the API (caller-owned structs and
# their sizes are part of it) with a new major version; AnyNewerVersion would promise that every
# future major still fits a consumer written today.
install(EXPORT sdreTargets NAMESPACE sdre:: FILE sdreTargets.cmake
  DESTINATION ${SDRE_INSTALL_CMAKEDIR} COMPONENT core)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sdreConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sdre-package/sdreConfig.cmake
  INSTALL_DESTINATION ${SDRE_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sdre-package/sdreConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sdre-package/sdreConfig.cmake
              ${PROJECT_BINARY_DIR}/sdre-package/sdreConfigVersion.cmake
  DESTINATION ${SDRE_INSTALL_CMAKEDIR} COMPONENT core)

# pkg-config. The prefix is found from the .pc file's own place (${pcfiledir}), so the file is
# right for `cmake --install --prefix P` with any P and after the tree is moved.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(SDRE_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(SDRE_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(SDRE_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH _sdre_pc_up "/p/${SDRE_INSTALL_PKGCONFIGDIR}" "/p")
  string(REGEX REPLACE "/$" "" _sdre_pc_up "${_sdre_pc_up}")
  set(SDRE_PC_PREFIX "\${pcfiledir}/${_sdre_pc_up}")
  set(SDRE_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(SDRE_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/sdre.pc.in ${PROJECT_BINARY_DIR}/sdre-package/sdre.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/sdre-package/sdre.pc
  DESTINATION ${SDRE_INSTALL_PKGCONFIGDIR} COMPONENT core)

# Host tools (not part of cross builds). The simulator library behind sdre-sil (sdre_host_sim)
# is not installed: its interfaces are still changing.
foreach(_tool sdre-gain sdre-sil sdre-bench)
  if(TARGET ${_tool})
    install(TARGETS ${_tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  endif()
endforeach()

# Docs, in the repository's layout so that their relative links still work.
file(GLOB _sdre_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${SDRE_INSTALL_DOCDIR} COMPONENT doc)
install(FILES ${_sdre_docs} DESTINATION ${SDRE_INSTALL_DOCDIR}/docs COMPONENT doc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/img DESTINATION ${SDRE_INSTALL_DOCDIR}/docs
        COMPONENT doc)
