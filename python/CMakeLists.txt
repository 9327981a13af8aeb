# The Python module `omnitraj` (docs/python.md): pybind11 bindings of the library (problem,
# plan, trajectory, registries) in python/src, the package's Python half in python/omnitraj.
# Built when Debian's pybind11-dev, python3-dev and python3-numpy are found; the build tree's
# python/ folder is importable (PYTHONPATH=build/python); `cmake --install` puts the package in
# <prefix>/lib/python3/dist-packages.
#
include(GNUInstallDirs)
# Debian's interpreter, not whatever python3 comes first on PATH (a pyenv one lacks numpy).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "omnitraj: Python module not built (needs pybind11-dev, python3-dev)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(numpy_missing)
  message(STATUS "omnitraj: Python module not built (${Python_EXECUTABLE} lacks numpy: python3-numpy)")
  return()
endif()
message(STATUS "omnitraj: Python module for ${Python_EXECUTABLE}")

file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(omnitraj_python MODULE ${module_sources})
set_target_properties(omnitraj_python PROPERTIES
  OUTPUT_NAME _omnitraj
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/omnitraj
  # <prefix>/lib/python3/dist-packages/omnitraj -> <prefix>/<libdir> (libomnitraj.so)
  INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(omnitraj_python PRIVATE omnitraj)
target_compile_options(omnitraj_python PRIVATE -Wall -Wextra)

# The package's Python files next to the module, so build/python is importable as it is.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/omnitraj/*.py)
foreach(f ${package_files})
  get_filename_component(n ${f} NAME)
  add_custom_command(TARGET omnitraj_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/omnitraj/${n})
endforeach()

# Debian's layout for Python packages (PYTHONPATH=<prefix>/lib/python3/dist-packages).
install(TARGETS omnitraj_python LIBRARY DESTINATION lib/python3/dist-packages/omnitraj)
install(FILES ${package_files} DESTINATION lib/python3/dist-packages/omnitraj)

if(OMNITRAJ_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing)
    message(WARNING "omnitraj: ${Python_EXECUTABLE} lacks pytest (python3-pytest): the Python tests are not registered")
  else()
    add_test(NAME python_module
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_module PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMNITRAJ_BINARY=${CMAKE_BINARY_DIR}/bin/omnitraj;OMNITRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endif()
