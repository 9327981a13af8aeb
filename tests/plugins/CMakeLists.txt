# The test plugins of tests/plugin_test.cpp and tests/check_test.cpp, built like the examples
# (omnitraj_in_tree_plugin, cmake/omnitrajInTreePlugins.cmake) into <build>/plugins/.
file(STRINGS ${PROJECT_SOURCE_DIR}/plugins/plugin_api.hpp abi_line
     REGEX "^#define OMNITRAJ_PLUGIN_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" abi "${abi_line}")
math(EXPR other_abi "${abi} + 100")

omnitraj_in_tree_plugin(test_extras ${CMAKE_CURRENT_SOURCE_DIR}/extras.cpp)
omnitraj_in_tree_plugin(test_clash ${CMAKE_CURRENT_SOURCE_DIR}/clash.cpp)
omnitraj_in_tree_plugin(test_no_entry ${CMAKE_CURRENT_SOURCE_DIR}/no_entry.cpp)
omnitraj_in_tree_plugin(test_other_abi ${CMAKE_CURRENT_SOURCE_DIR}/foreign.cpp)
target_compile_definitions(omnitraj_plugin_test_other_abi PRIVATE
  FOREIGN_ABI=${other_abi} FOREIGN_VERSION="9.0.0")
omnitraj_in_tree_plugin(test_other_version ${CMAKE_CURRENT_SOURCE_DIR}/foreign.cpp)
target_compile_definitions(omnitraj_plugin_test_other_version PRIVATE
  FOREIGN_ABI=${abi} FOREIGN_VERSION="0.0.1")
# The clearance example built with other Eigen alignment: the layout check must refuse it.
omnitraj_in_tree_plugin(test_unaligned ${OMNITRAJ_EXAMPLE_PLUGINS_DIR}/clearance/clearance.cpp)
target_compile_definitions(omnitraj_plugin_test_unaligned PRIVATE EIGEN_MAX_STATIC_ALIGN_BYTES=0)

# What the plugin and check tests load.
add_custom_target(omnitraj_test_plugins)
foreach(p clearance camera_target test_extras test_clash test_no_entry test_other_abi
          test_other_version test_unaligned)
  add_dependencies(omnitraj_test_plugins omnitraj_plugin_${p})
endforeach()
