# The optional libraries: NLopt, Ipopt and Ceres (solver backends, solvers/), SQLite (the
# studies' results database, study/, and the `omnitraj study` commands) and OMPL (the SE(3)
# front end, frontend/se3_search.cpp: `--front-end se3|auto`).
#   -DOMNITRAJ_WITH_<NAME>=ON   (the default) the library is required: configuring fails, saying
#                               how to install it or turn it off, when it is not found;
#   -DOMNITRAJ_WITH_<NAME>=OFF  omnitraj is built without it: its solvers are not registered
#                               (asking for one by name says it is not built in and how to
#                               have it), or there are no study commands, or no SE(3) front
#                               end (asking for it says so).
# ON rather than "when found", so that a build never lacks a backend by accident.
# `omnitraj --version` and `omnitraj list` say what was built in; core/build_config.hpp (written
# from core/build_config.hpp.in into the build tree) tells the code.
option(OMNITRAJ_WITH_NLOPT "Build the NLopt backends (nlopt_*)" ON)
option(OMNITRAJ_WITH_IPOPT "Build the Ipopt backends (ipopt, ipopt_constrained)" ON)
option(OMNITRAJ_WITH_CERES "Build the Ceres backend (ceres_lbfgs)" ON)
option(OMNITRAJ_WITH_SQLITE "Build the studies' results database and the study commands" ON)
option(OMNITRAJ_WITH_OMPL "Build the SE(3) front end (OMPL's planners)" ON)

function(omnitraj_require_found name found option debian_package)
  if(NOT found)
    message(FATAL_ERROR "omnitraj: ${name} was not found. Install it (Debian: ${debian_package}) "
                        "or configure with -D${option}=OFF to build without it.")
  endif()
endfunction()

if(OMNITRAJ_WITH_NLOPT)
  # There are two NLopt config packages (nlopt, nlopt_cxx); either provides the C API we use.
  find_package(NLopt CONFIG QUIET)
  omnitraj_require_found(NLopt "${NLopt_FOUND}" OMNITRAJ_WITH_NLOPT libnlopt-cxx-dev)
  set(OMNITRAJ_NLOPT_VERSION ${NLopt_VERSION})
endif()
if(OMNITRAJ_WITH_CERES)
  find_package(Ceres QUIET)  # its dependency search is chatty
  omnitraj_require_found(Ceres "${Ceres_FOUND}" OMNITRAJ_WITH_CERES libceres-dev)
  set(OMNITRAJ_CERES_VERSION ${Ceres_VERSION})
endif()
if(OMNITRAJ_WITH_IPOPT)
  # Ipopt 3.11's headers need its pkg-config cflags (-I.../coin -DHAVE_CSTDDEF).
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  endif()
  omnitraj_require_found(Ipopt "${IPOPT_FOUND}" OMNITRAJ_WITH_IPOPT
                         "coinor-libipopt-dev and pkg-config")
  set(OMNITRAJ_IPOPT_VERSION ${IPOPT_VERSION})
endif()
if(OMNITRAJ_WITH_SQLITE)
  find_package(SQLite3 QUIET)
  omnitraj_require_found(SQLite "${SQLite3_FOUND}" OMNITRAJ_WITH_SQLITE libsqlite3-dev)
  set(OMNITRAJ_SQLITE_VERSION ${SQLite3_VERSION})
endif()

if(OMNITRAJ_WITH_OMPL)
  find_package(ompl QUIET)
  omnitraj_require_found(OMPL "${ompl_FOUND}" OMNITRAJ_WITH_OMPL libompl-dev)
  set(OMNITRAJ_OMPL_VERSION ${OMPL_VERSION})
endif()

set(without "")
foreach(name NLOPT IPOPT CERES SQLITE OMPL)
  if(NOT OMNITRAJ_WITH_${name})
    string(TOLOWER ${name} lower)
    list(APPEND without ${lower})
  endif()
endforeach()
if(without)
  string(REPLACE ";" ", " without "${without}")
  message(STATUS "omnitraj: built without ${without}")
endif()

configure_file(${PROJECT_SOURCE_DIR}/core/build_config.hpp.in
               ${PROJECT_BINARY_DIR}/generated/core/build_config.hpp @ONLY)
