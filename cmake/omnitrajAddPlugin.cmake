# omnitraj_add_plugin(<name> <source>...)
#
# Builds the omnitraj plugin lib<name>.so from the given sources (which define the entry
# point with OMNITRAJ_PLUGIN from "plugins/plugin_api.hpp"), linked against omnitraj::omnitraj:
#
#   find_package(omnitraj 0.1 REQUIRED)
#   omnitraj_add_plugin(my_terms my_terms.cpp)
#
# Load it with `omnitraj plan ... --plugin build/libmy_terms.so` or "plugins": [...] in a
# problem file. The plugin's symbols are hidden except the entry point, so two plugins never
# bind each other's functions. Build it with the compiler and flags omnitraj was built with
# (the loader refuses a plugin whose shared types have another layout).
function(omnitraj_add_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "omnitraj_add_plugin(${name} ...): name the plugin's source files")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE omnitraj::omnitraj)
  target_compile_features(${name} PRIVATE cxx_std_17)
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
endfunction()
