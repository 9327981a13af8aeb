# Optimisation backends behind one Solver interface; they know nothing of trajectories.
omnitraj_layer(solvers DEPENDS core)

# External backends (required; Debian: libnlopt-cxx-dev coinor-libipopt-dev libceres-dev).
# There are two NLopt config packages (nlopt, nlopt_cxx); either provides the C API we use.
find_package(NLopt CONFIG REQUIRED)
find_package(Ceres REQUIRED QUIET)  # its dependency search is chatty
find_package(PkgConfig REQUIRED)
# Ipopt 3.11's headers need its pkg-config cflags (-I.../coin -DHAVE_CSTDDEF).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# One target with every external dependency, so that a target using the solvers' objects
# through $<TARGET_OBJECTS:omnitraj_solvers> (the shared library) can link them as well.
add_library(omnitraj_solver_deps INTERFACE)
target_link_libraries(omnitraj_solver_deps INTERFACE ${NLOPT_LIBRARIES} Ceres::ceres
  PkgConfig::IPOPT)
target_link_libraries(omnitraj_solvers PUBLIC omnitraj_solver_deps)
