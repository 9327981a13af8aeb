# The public API: the headers `cmake --install` puts under <prefix>/include/omnitraj/<folder>/.
# These are the entry points; every project header they include, transitively, is installed
# with them (a public header must compile from the install prefix alone), and nothing else:
# the rest of every layer (the backends, the front end, the studies, the bench, ...) stays
# internal and may change without notice.
set(OMNITRAJ_PUBLIC_HEADERS
  planner/planner.hpp            # Planner: from a problem to a checked trajectory
  problem/problem_spec.hpp       # ProblemSpec: the problem in code
  problem/scenarios.hpp          # the built-in scenarios as ProblemSpecs
  penalties/penalty.hpp          # the Penalty interface and its registry
  attitude/attitude_map.hpp      # the AttitudeMap interface and its registry
  attitude/legacy_attitude_map.hpp  # ABI 4's attitude-map form, deprecated, for one release
  solvers/solver.hpp             # the Solver and ConstrainedSolver interfaces and their registry
  plugins/plugin_api.hpp         # the one header a plugin includes
  plugins/plugin_loader.hpp      # loading plugins from a program
  io/problem_reader.hpp          # the files: problem, trajectory and vehicle files
  io/problem_writer.hpp
  io/trajectory_reader.hpp
  io/trajectory_writer.hpp
  io/vehicle_file.hpp
  verify/gradient_checker.hpp)   # finite-difference checks of terms, for plugins' own tests

# omnitraj_header_closure(<out_var> <header>...): the headers and every header of this project
# they include with #include "...", transitively, as paths relative to the source root. An
# include that names no file of the tree is an error: an installed header could not find it.
# The headers read are configure dependencies, so that a new include re-runs CMake.
function(omnitraj_header_closure out)
  set(pending ${ARGN})
  set(done "")
  while(pending)
    list(POP_FRONT pending header)
    if(header IN_LIST done)
      continue()
    endif()
    set(path ${PROJECT_SOURCE_DIR}/${header})
    if(NOT EXISTS ${path})
      message(FATAL_ERROR "public headers: '${header}' is not a file of the source tree "
                          "(included by a public header; see cmake/omnitrajPublicHeaders.cmake)")
    endif()
    list(APPEND done ${header})
    set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
    file(STRINGS ${path} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" included "${line}")
      list(APPEND pending ${included})
    endforeach()
  endwhile()
  list(SORT done)
  set(${out} ${done} PARENT_SCOPE)
endfunction()
