# A plugin as an outside project: only the installed omnitraj package is needed.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<omnitraj prefix> && cmake --build build
#   omnitraj plan problem.json -o out.json --plugin build/libcamera_target.so
cmake_minimum_required(VERSION 3.16)
project(camera_target_plugin LANGUAGES CXX)

find_package(omnitraj 0.1 REQUIRED)
omnitraj_add_plugin(camera_target camera_target.cpp)
