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

# Every module is an OBJECT library so that tests link just the module they exercise
# and the shared library libomnitraj is the union of all of them.
function(omnitraj_module name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

add_subdirectory(attitude)
add_subdirectory(core)
add_subdirectory(penalties)
add_subdirectory(solvers)
add_subdirectory(io)
add_subdirectory(app)
# Optional parts, each built when its folder exists.
foreach(part frontend plugins fuzz)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(OMNITRAJ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNITRAJ_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Installation and the CMake package for plugins and outside projects.
include(${PROJECT_SOURCE_DIR}/cmake/omnitrajInstall.cmake)
# The plugin and check tests load the plugins built in plugins/.
if(TARGET omnitraj_test_plugins)
  foreach(t plugin_test check_test)
    if(TARGET ${t})
      add_dependencies(${t} omnitraj_test_plugins)
    endif()
  endforeach()
endif()
