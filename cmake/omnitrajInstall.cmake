# `cmake --install` puts the library, the program, the public headers (under
# include/omnitraj/<folder>, so that #include "planner/planner.hpp" works with include dir
# <prefix>/include/omnitraj; cmake/omnitrajPublicHeaders.cmake says which) and
# the CMake package lib/cmake/omnitraj, for plugins and other outside projects:
#   find_package(omnitraj 0.1 REQUIRED)
#   omnitraj_add_plugin(my_terms my_terms.cpp)      # or: target_link_libraries(x omnitraj::omnitraj)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The version in plugins/plugin_api.hpp (what plugins are checked against) must be this one.
file(STRINGS ${PROJECT_SOURCE_DIR}/plugins/plugin_api.hpp version_line
     REGEX "^#define OMNITRAJ_VERSION_STRING ")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" header_version "${version_line}")
if(NOT header_version STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "plugins/plugin_api.hpp says omnitraj ${header_version} but the project is "
                      "${PROJECT_VERSION}: update OMNITRAJ_VERSION_* there")
endif()
file(STRINGS ${PROJECT_SOURCE_DIR}/plugins/plugin_api.hpp abi_line
     REGEX "^#define OMNITRAJ_PLUGIN_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" OMNITRAJ_PLUGIN_ABI_VERSION "${abi_line}")

set(OMNITRAJ_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/omnitraj)
set(OMNITRAJ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/omnitraj)

# The installed program finds the installed library next to it.
set_target_properties(omnitraj_cli PROPERTIES
  EXPORT_NAME cli
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS omnitraj omnitraj_cli EXPORT omnitrajTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${OMNITRAJ_INSTALL_INCLUDEDIR})

# The public headers and what they include (cmake/omnitrajPublicHeaders.cmake), each in its
# folder; no other header of any layer.
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajPublicHeaders.cmake)
omnitraj_header_closure(installed_headers ${OMNITRAJ_PUBLIC_HEADERS})
foreach(header ${installed_headers})
  get_filename_component(folder ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header}
          DESTINATION ${OMNITRAJ_INSTALL_INCLUDEDIR}/${folder})
endforeach()
# The plugin API's earlier path, forwarding with a deprecation warning.
install(FILES ${PROJECT_SOURCE_DIR}/plugins/deprecated/core/plugin_api.hpp
        DESTINATION ${OMNITRAJ_INSTALL_INCLUDEDIR}/core)

install(EXPORT omnitrajTargets NAMESPACE omnitraj:: DESTINATION ${OMNITRAJ_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/omnitrajConfig.cmake.in
  ${PROJECT_BINARY_DIR}/omnitrajConfig.cmake
  INSTALL_DESTINATION ${OMNITRAJ_INSTALL_CMAKEDIR}
  PATH_VARS OMNITRAJ_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
# A plugin needs the same major.minor (the loader checks that too).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omnitrajConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omnitrajConfig.cmake
              ${PROJECT_BINARY_DIR}/omnitrajConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/omnitrajAddPlugin.cmake
        DESTINATION ${OMNITRAJ_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/docs/plugins.md DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)
