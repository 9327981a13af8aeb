find_package(GTest REQUIRED)
include(GoogleTest)

# The slowest test of each heavy executable, in seconds under the sanitizers (their
# CTestCostData.txt, 2026-12-21). ctest -j starts tests of a higher COST first when it has no
# timings of its own, as on a fresh CI machine; without this the longest tests could start
# last and run alone on one core at the end (about 180 s of the sanitized suite's 870 s).
set(omnitraj_test_costs
  determinism_test 120 bench_command_test 110 check_test 70 corridor_generation_test 55
  failure_handling_test 45 study_command_test 45 scenario_test 40 feasibility_test 35
  tilt_rate_test 32 cli_test 28 simulate_test 18 suite_test 18 hostile_input_test 17
  actuators_plan_test 13 se3_front_end_test 40 refinement_test 27 certificate_test 40
  fly_test 30 replan_test 10)

# One executable per test file, linked to the modules it exercises only, so a module's tests
# build without the rest of the tree.
function(omnitraj_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    message(FATAL_ERROR "tests/CMakeLists.txt: omnitraj_test(${name}) but ${name}.cpp is missing")
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(cost 1)
  list(FIND omnitraj_test_costs ${name} at)
  if(at GREATER -1)
    math(EXPR at "${at} + 1")
    list(GET omnitraj_test_costs ${at} cost)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMNITRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}" COST ${cost})
endfunction()

omnitraj_test(attitude_maps_test LIBS omnitraj_attitude)
omnitraj_test(attitude_jerk_test LIBS omnitraj_attitude)
omnitraj_test(legacy_attitude_map_test LIBS omnitraj_attitude)
omnitraj_test(actuators_test LIBS omnitraj_state)
omnitraj_test(actuators_io_test LIBS omnitraj)
omnitraj_test(actuators_plan_test LIBS omnitraj)
omnitraj_test(polytope_test LIBS omnitraj_math)
omnitraj_test(waypoint_map_test LIBS omnitraj_math)
omnitraj_test(minco_test LIBS omnitraj_math)
omnitraj_test(lbfgs_test LIBS omnitraj_solvers)
omnitraj_test(problem_reader_test LIBS omnitraj)
omnitraj_test(penalties_test LIBS omnitraj)
omnitraj_test(rotor_terms_test LIBS omnitraj)
omnitraj_test(tilt_rate_test LIBS omnitraj)
omnitraj_test(angular_jerk_chain_test LIBS omnitraj)
omnitraj_test(objective_test LIBS omnitraj)
omnitraj_test(scenario_test LIBS omnitraj)
omnitraj_test(cli_test LIBS omnitraj)
omnitraj_test(initial_guess_test LIBS omnitraj)
omnitraj_test(bench_runner_test LIBS omnitraj)
foreach(t map_test map_check_test occupancy_grid_test path_search_test column_distance_test
          corridor_generation_test pipeline_test bench_command_test constrained_test plugin_test
          check_test omav_limits_test simulate_test determinism_test failure_handling_test
          mesh_map_test)
  omnitraj_test(${t} LIBS omnitraj)
endforeach()
omnitraj_test(solver_conformance_test LIBS omnitraj_solvers)
omnitraj_test(objective_alloc_test LIBS omnitraj)
omnitraj_test(cache_line_test LIBS omnitraj_core)
omnitraj_test(registry_test LIBS omnitraj_core)
omnitraj_test(mesh_worlds_test LIBS omnitraj)
if(OMNITRAJ_WITH_OMPL)  # the SE(3) front end is OMPL's
  omnitraj_test(se3_front_end_test LIBS omnitraj)
  add_dependencies(se3_front_end_test omnitraj_cli)  # its command tests run the program
endif()
add_dependencies(mesh_worlds_test omnitraj_cli)  # its command tests run the program
# An object layer brings its own objects only: the frontend's, and those of every layer below it
# that they call.
omnitraj_test(octomap_test LIBS omnitraj_frontend omnitraj_io omnitraj_planner omnitraj_problem
              omnitraj_plugins omnitraj_solvers omnitraj_penalties omnitraj_attitude
              omnitraj_state omnitraj_math omnitraj_core)
omnitraj_test(piece_pool_test LIBS omnitraj)
omnitraj_test(piece_sampler_test LIBS omnitraj)
if(OMNITRAJ_WITH_IPOPT)  # the one Ipopt lock: nothing to test without Ipopt
  omnitraj_test(ipopt_threads_test LIBS omnitraj)
endif()
# The PCD point-cloud reader and its LZF decompressor, against the test's own writer. The
# layers are OBJECT libraries, whose objects are not passed on to what links them, so the
# front end's layers are listed (not the whole library: the test builds without the rest).
omnitraj_test(pcd_reader_test LIBS omnitraj_frontend omnitraj_io omnitraj_planner
              omnitraj_problem omnitraj_plugins omnitraj_solvers omnitraj_penalties
              omnitraj_attitude omnitraj_state omnitraj_math omnitraj_core)

# Studies (study/, `omnitraj study`): the statistics against hand-computed values, and the
# command through the real program (which needs the results database: SQLite).
omnitraj_test(study_statistics_test LIBS omnitraj)
if(OMNITRAJ_WITH_SQLITE)
  omnitraj_test(study_command_test LIBS omnitraj)
  add_dependencies(study_command_test omnitraj_cli)
  omnitraj_test(study_report_test LIBS omnitraj)
  add_dependencies(study_report_test omnitraj_cli)
endif()

# The test plugins (tests/plugins/); the plugin and check tests load them and the examples.
add_subdirectory(plugins)
add_dependencies(plugin_test omnitraj_test_plugins)
add_dependencies(check_test omnitraj_test_plugins)

# These run the real program.
foreach(t scenario_test cli_test pipeline_test bench_command_test plugin_test check_test actuators_io_test
          simulate_test determinism_test failure_handling_test)
  if(TARGET ${t})
    add_dependencies(${t} omnitraj_cli)
  endif()
endforeach()

# The layer check (tools/check_layers) on this tree, on planted faults, and its graph in the docs.
add_test(NAME check_layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh
         ${PROJECT_SOURCE_DIR})
omnitraj_test(terms_api_test LIBS omnitraj)

# The README's "library in 20 lines" is examples/library.cpp: built, run on the slot with
# ipopt_constrained (it must plan a verified trajectory; so only with Ipopt), and compared with
# the README's text.
add_executable(library_example ${PROJECT_SOURCE_DIR}/examples/library.cpp)
target_link_libraries(library_example PRIVATE omnitraj)
if(OMNITRAJ_WITH_IPOPT)
  add_test(NAME library_example
           COMMAND library_example ${PROJECT_SOURCE_DIR}/examples/slot.json
                   ${CMAKE_CURRENT_BINARY_DIR}/library_example.traj.json)
endif()
add_test(NAME readme_library_is_the_example
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/library.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example_check.cmake)

# Hostile input and failing writes, run through the real program under time and memory budgets.
omnitraj_test(hostile_input_test LIBS omnitraj)
add_dependencies(hostile_input_test omnitraj_cli)

# The hard-but-feasible suite (bench/hard_suite, `omnitraj suite`); it runs the program.
omnitraj_test(suite_test LIBS omnitraj)
add_dependencies(suite_test omnitraj_cli)
omnitraj_test(feasibility_test LIBS omnitraj)
add_dependencies(feasibility_test omnitraj_cli)
# The feasibility target: >= 99 % of the default hard suite verified with every attitude map,
# by the planner and by the independent check (in process: no program, no files).
omnitraj_test(suite_verified_test LIBS omnitraj)
if(OMNITRAJ_SANITIZE OR OMNITRAJ_FUZZ)  # about 10 times slower: a share of the suite
  target_compile_definitions(suite_verified_test PRIVATE OMNITRAJ_SANITIZED_BUILD=1)
  if(TARGET study_command_test)  # ... and studies of short runs
    target_compile_definitions(study_command_test PRIVATE OMNITRAJ_SANITIZED_BUILD=1)
  endif()
endif()
omnitraj_test(independent_check_test LIBS omnitraj_verify)
# GJK against FCL: the test needs FCL's own headers and library.
omnitraj_test(fcl_agreement_test LIBS omnitraj fcl)
omnitraj_test(worlds_cli_test LIBS omnitraj)
add_dependencies(worlds_cli_test omnitraj_cli)  # it runs the program
omnitraj_test(cloud_sink_test LIBS omnitraj)
omnitraj_test(refinement_test LIBS omnitraj)
omnitraj_test(certificate_test LIBS omnitraj)
omnitraj_test(replan_test LIBS omnitraj)
omnitraj_test(fly_test LIBS omnitraj)
omnitraj_test(frames_test LIBS omnitraj)

# The exports, each read back by an independent reader (tests/js: @mcap/core, node-mavlink;
# tests/python: python3-rosbag, csv) against the values export_reference computes without
# flight/ (docs/flying.md). They need node and tests/js/node_modules (tools/test.sh: npm ci).
add_executable(export_reference tools/export_reference.cpp)
target_link_libraries(export_reference PRIVATE omnitraj)
add_dependencies(export_reference omnitraj_cli)
foreach(kind ros px4)
  add_test(NAME export_${kind}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_${kind}_test.sh
                   $<TARGET_FILE:omnitraj_cli> $<TARGET_FILE:export_reference> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/export_${kind})
endforeach()
if(OMNITRAJ_SANITIZE OR OMNITRAJ_FUZZ)  # 100 000 samples per random trajectory: a share of them
  target_compile_definitions(certificate_test PRIVATE OMNITRAJ_SANITIZED_BUILD=1)
endif()
