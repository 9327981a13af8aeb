# Optimisation backends behind one Solver interface; they know nothing of trajectories.
# The external backends are optional (cmake/omnitrajOptionalDeps.cmake; Debian:
# libnlopt-cxx-dev coinor-libipopt-dev libceres-dev): the sources of a library that is not
# built in are left out, and external_solvers.cpp registers only the backends built.
set(left_out "")
if(NOT OMNITRAJ_WITH_NLOPT)
  list(APPEND left_out nlopt_backend.cpp nlopt_common.cpp nlopt_constrained.cpp)
endif()
if(NOT OMNITRAJ_WITH_IPOPT)
  list(APPEND left_out ipopt_backend.cpp ipopt_common.cpp ipopt_constrained.cpp)
endif()
if(NOT OMNITRAJ_WITH_CERES)
  list(APPEND left_out ceres_backend.cpp)
endif()
omnitraj_layer(solvers DEPENDS core LEAVE_OUT ${left_out})

# One target with every external dependency built in, so that a target using the solvers'
# objects through $<TARGET_OBJECTS:omnitraj_solvers> (the shared library) can link them too.
add_library(omnitraj_solver_deps INTERFACE)
if(OMNITRAJ_WITH_NLOPT)
  target_link_libraries(omnitraj_solver_deps INTERFACE ${NLOPT_LIBRARIES})
endif()
if(OMNITRAJ_WITH_CERES)
  target_link_libraries(omnitraj_solver_deps INTERFACE Ceres::ceres)
endif()
if(OMNITRAJ_WITH_IPOPT)
  target_link_libraries(omnitraj_solver_deps INTERFACE PkgConfig::IPOPT)
endif()
target_link_libraries(omnitraj_solvers PUBLIC omnitraj_solver_deps)
