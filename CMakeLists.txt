cmake_minimum_required(VERSION 3.16)
project(omnitraj VERSION 0.1.0 LANGUAGES CXX)

# Release with -O3 unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(OMNITRAJ_BUILD_TESTS "Build the GoogleTest suite" ON)
# The build machine's own instruction set (-march=native: AVX2/FMA where it has them). Off by
# default so that builds and packages run on any x86-64; a plugin built with other flags than
# the library is refused by the loader's layout check (plugins/plugin_api.hpp). Measured in
# bench/README.md ("Vector width").
option(OMNITRAJ_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)
if(OMNITRAJ_NATIVE)
  add_compile_options(-march=native)
endif()
option(OMNITRAJ_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
# Reliability builds (see docs/reliability.md, tools/ci-sanitizers.sh, tools/ci-fuzz.sh):
# every module, test and program with ASan + UBSan (any finding aborts), and with clang also
# the coverage hooks libFuzzer needs, so that the fuzz/ targets can link the same objects.
option(OMNITRAJ_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMNITRAJ_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies OMNITRAJ_SANITIZE)" OFF)
if(OMNITRAJ_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OMNITRAJ_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()
if(OMNITRAJ_SANITIZE OR OMNITRAJ_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OMNITRAJ_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# NLopt, Ipopt, Ceres and SQLite: OMNITRAJ_WITH_NLOPT, _IPOPT, _CERES, _SQLITE (default ON).
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajOptionalDeps.cmake)

# The layers (docs/architecture.md): every top-level folder is one library, omnitraj_<folder>,
# that links the folders below it and nothing else. tools/check_layers reads these calls and
# the includes, and fails on an include of a folder that is not listed or on a cycle.
#   omnitraj_layer(<folder> [DEPENDS <folder>...] [LEAVE_OUT <file.cpp>...])
# A folder with .cpp files is an OBJECT library (tests link just the layers they exercise, and
# the shared library libomnitraj is their union); a folder of headers only is INTERFACE.
# LEAVE_OUT names sources of the folder that this build does not compile (those of an optional
# library that is not built in).
function(omnitraj_layer folder)
  cmake_parse_arguments(L "" "" "DEPENDS;LEAVE_OUT" ${ARGN})
  set(name omnitraj_${folder})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(file ${L_LEAVE_OUT})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
      message(FATAL_ERROR "omnitraj_layer(${folder} ... LEAVE_OUT ${file}): no such file")
    endif()
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  endforeach()
  if(sources)
    add_library(${name} OBJECT ${sources})
    set(scope PUBLIC)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
    set_property(GLOBAL APPEND PROPERTY OMNITRAJ_OBJECT_LAYERS ${name})
  else()
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  # The generated headers (core/build_config.hpp) are under the build tree's generated/.
  target_include_directories(${name} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
  target_link_libraries(${name} ${scope} Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
  foreach(dep ${L_DEPENDS})
    target_link_libraries(${name} ${scope} omnitraj_${dep})
  endforeach()
endfunction()

# Bottom to top; a folder may use only those above it in this list.
foreach(layer core math state attitude penalties solvers plugins problem planner io flight
              frontend verify sim fly bench study)
  add_subdirectory(${layer})
endforeach()

# libomnitraj.so: the union of every layer's objects.
get_property(object_layers GLOBAL PROPERTY OMNITRAJ_OBJECT_LAYERS)
set(layer_objects "")
foreach(l ${object_layers})
  list(APPEND layer_objects $<TARGET_OBJECTS:${l}>)
endforeach()
add_library(omnitraj SHARED ${layer_objects})
target_include_directories(omnitraj PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# The backends' libraries are the shared library's own business: the installed package
# (cmake/omnitrajInstall.cmake) exports only what its headers need.
target_link_libraries(omnitraj PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:omnitraj_solver_deps> $<BUILD_INTERFACE:omnitraj_math_deps>
  $<BUILD_INTERFACE:omnitraj_io_deps> $<BUILD_INTERFACE:omnitraj_frontend_deps>
  $<BUILD_INTERFACE:omnitraj_flight_deps>
  ${CMAKE_DL_LIBS})
if(OMNITRAJ_WITH_SQLITE)
  target_link_libraries(omnitraj PRIVATE SQLite::SQLite3)
endif()

add_subdirectory(app)
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajInTreePlugins.cmake)
if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

if(OMNITRAJ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module (python/, docs/python.md). Not with the sanitizers: the interpreter would
# need their runtime preloaded.
option(OMNITRAJ_PYTHON "Build the Python module when pybind11 and numpy are found" ON)
if(OMNITRAJ_PYTHON AND NOT OMNITRAJ_SANITIZE AND NOT OMNITRAJ_FUZZ)
  add_subdirectory(python)
endif()

# Installation and the CMake package for plugins and outside projects.
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajInstall.cmake)
