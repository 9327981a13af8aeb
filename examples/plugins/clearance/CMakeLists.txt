# A plugin as an outside project: only the installed omnitraj package is needed.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<omnitraj prefix> && cmake --build build
#   omnitraj plan problem.json -o out.json --plugin build/libclearance.so
cmake_minimum_required(VERSION 3.16)
project(clearance_plugin LANGUAGES CXX)

find_package(omnitraj 0.1 REQUIRED)
omnitraj_add_plugin(clearance clearance.cpp)

# Its own tests: the gradient checker on the term (C++), and `omnitraj check` on a problem.
enable_testing()
add_executable(clearance_test clearance_test.cpp)
target_link_libraries(clearance_test PRIVATE omnitraj::omnitraj)
target_compile_definitions(clearance_test PRIVATE
  PLUGIN_FILE="$<TARGET_FILE:clearance>" PROBLEM_FILE="${CMAKE_CURRENT_SOURCE_DIR}/problem.json")
add_test(NAME clearance_gradient COMMAND clearance_test)
add_test(NAME clearance_omnitraj_check
  COMMAND ${OMNITRAJ_EXECUTABLE} check ${CMAKE_CURRENT_SOURCE_DIR}/problem.json
          --plugin $<TARGET_FILE:clearance>)
