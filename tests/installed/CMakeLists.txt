# The installed package's headers, as an outside project sees them (tools/ci-plugins.sh
# configures this against a temporary install prefix):
#   - internal headers are not installed (checked here, at configure time);
#   - every installed header compiles alone, twice in a row, with nothing but the prefix and
#     the package's dependencies on the include path (target headers_alone; the deprecated
#     core/plugin_api.hpp is the first include of the old_include plugin instead);
#   - a plugin that includes the plugin API by its earlier path (core/plugin_api.hpp) and one
#     that includes plugins/plugin_api.hpp both build (old_include, new_include: one source,
#     include_path_plugin.cpp, built both ways); the script
#     builds each on its own and reads the warnings.
cmake_minimum_required(VERSION 3.16)
project(omnitraj_installed_headers LANGUAGES CXX)

find_package(omnitraj 0.1 REQUIRED)

# One header of each kind that stays internal: a backend's (it needs its library's headers),
# the built-in solver, the JSON file helpers, the front end, the bench, the studies, the
# simulation, the independent check.
foreach(internal solvers/ipopt_common.hpp solvers/nlopt_backend.hpp solvers/lbfgs.hpp
                 io/json_file.hpp frontend/pipeline.hpp bench/bench_runner.hpp
                 study/results_db.hpp sim/simulator.hpp verify/independent_check.hpp)
  if(EXISTS ${OMNITRAJ_INCLUDE_DIR}/${internal})
    message(FATAL_ERROR "the internal header ${internal} is installed "
                        "(${OMNITRAJ_INCLUDE_DIR}); see cmake/omnitrajPublicHeaders.cmake")
  endif()
endforeach()

file(GLOB_RECURSE headers RELATIVE ${OMNITRAJ_INCLUDE_DIR} ${OMNITRAJ_INCLUDE_DIR}/*.hpp)
if(NOT headers)
  message(FATAL_ERROR "no header installed under ${OMNITRAJ_INCLUDE_DIR}")
endif()
# The old_include plugin includes this one first, alone, and its warning is the subject there.
list(REMOVE_ITEM headers core/plugin_api.hpp)
set(sources "")
foreach(header ${headers})
  string(MAKE_C_IDENTIFIER ${header} id)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/alone/${id}.cpp)
  # Twice: the second inclusion must add nothing (include guard).
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n#include \"${header}\"\n")
  list(APPEND sources ${source})
endforeach()
add_library(headers_alone OBJECT ${sources})
target_link_libraries(headers_alone PRIVATE omnitraj::omnitraj)
target_compile_features(headers_alone PRIVATE cxx_std_17)

omnitraj_add_plugin(old_include include_path_plugin.cpp)
target_compile_definitions(old_include PRIVATE OMNITRAJ_TEST_OLD_INCLUDE PLUGIN_NAME="old_include")
omnitraj_add_plugin(new_include include_path_plugin.cpp)
target_compile_definitions(new_include PRIVATE PLUGIN_NAME="new_include")
