# Included by the top-level CMakeLists.txt once libomnitraj exists: the example plugins of
# examples/plugins/ (each folder is also a standalone project that tools/ci-plugins.sh builds
# against the INSTALLED package, as a user would), built here as well for the tests that load
# them, and omnitraj_in_tree_plugin() for the test plugins (tests/plugins/). Everything lands in
# <build>/plugins/.
if(NOT TARGET omnitraj::omnitraj)
  add_library(omnitraj::omnitraj ALIAS omnitraj)
endif()
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajAddPlugin.cmake)

set(OMNITRAJ_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
function(omnitraj_in_tree_plugin file_name)
  omnitraj_add_plugin(omnitraj_plugin_${file_name} ${ARGN})
  set_target_properties(omnitraj_plugin_${file_name} PROPERTIES OUTPUT_NAME ${file_name}
    LIBRARY_OUTPUT_DIRECTORY ${OMNITRAJ_PLUGIN_OUTPUT_DIR})
  target_compile_options(omnitraj_plugin_${file_name} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

set(OMNITRAJ_EXAMPLE_PLUGINS_DIR ${PROJECT_SOURCE_DIR}/examples/plugins)
omnitraj_in_tree_plugin(clearance ${OMNITRAJ_EXAMPLE_PLUGINS_DIR}/clearance/clearance.cpp)
omnitraj_in_tree_plugin(camera_target
  ${OMNITRAJ_EXAMPLE_PLUGINS_DIR}/camera_target/camera_target.cpp)
