# Included by the top-level CMakeLists.txt once libomnitraj exists. In the main build: the example plugins (each folder is also a standalone project that
# tools/ci-plugins.sh builds against the INSTALLED package, as a user would) and, with the
# tests, the test plugins of tests/plugin_test.cpp and tests/check_test.cpp. Everything lands
# in <build>/plugins/.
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

omnitraj_in_tree_plugin(clearance ${CMAKE_CURRENT_LIST_DIR}/clearance/clearance.cpp)
omnitraj_in_tree_plugin(camera_target ${CMAKE_CURRENT_LIST_DIR}/camera_target/camera_target.cpp)

if(OMNITRAJ_BUILD_TESTS)
  file(STRINGS ${PROJECT_SOURCE_DIR}/plugins/plugin_api.hpp abi_line
       REGEX "^#define OMNITRAJ_PLUGIN_ABI_VERSION [0-9]+")
  string(REGEX REPLACE ".* ([0-9]+)$" "\\1" abi "${abi_line}")
  math(EXPR other_abi "${abi} + 100")

  omnitraj_in_tree_plugin(test_extras ${CMAKE_CURRENT_LIST_DIR}/testing/extras.cpp)
  omnitraj_in_tree_plugin(test_clash ${CMAKE_CURRENT_LIST_DIR}/testing/clash.cpp)
  omnitraj_in_tree_plugin(test_no_entry ${CMAKE_CURRENT_LIST_DIR}/testing/no_entry.cpp)
  omnitraj_in_tree_plugin(test_other_abi ${CMAKE_CURRENT_LIST_DIR}/testing/foreign.cpp)
  target_compile_definitions(omnitraj_plugin_test_other_abi PRIVATE
    FOREIGN_ABI=${other_abi} FOREIGN_VERSION="9.0.0")
  omnitraj_in_tree_plugin(test_other_version ${CMAKE_CURRENT_LIST_DIR}/testing/foreign.cpp)
  target_compile_definitions(omnitraj_plugin_test_other_version PRIVATE
    FOREIGN_ABI=${abi} FOREIGN_VERSION="0.0.1")
  # The clearance example built with other Eigen alignment: the layout check must refuse it.
  omnitraj_in_tree_plugin(test_unaligned ${CMAKE_CURRENT_LIST_DIR}/clearance/clearance.cpp)
  target_compile_definitions(omnitraj_plugin_test_unaligned PRIVATE EIGEN_MAX_STATIC_ALIGN_BYTES=0)

  add_custom_target(omnitraj_test_plugins)
  foreach(p clearance camera_target test_extras test_clash test_no_entry test_other_abi
            test_other_version test_unaligned)
    add_dependencies(omnitraj_test_plugins omnitraj_plugin_${p})
  endforeach()
endif()
