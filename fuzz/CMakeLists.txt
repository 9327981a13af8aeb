# libFuzzer targets (docs/reliability.md): built only with clang and -DOMNITRAJ_FUZZ=ON, which
# also builds every module with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt), so a finding anywhere in the library stops the fuzzer. Run them with
# tools/ci-fuzz.sh; each target's seed corpus is fuzz/corpus/<target>/.
if(NOT OMNITRAJ_FUZZ OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  return()
endif()

function(omnitraj_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE omnitraj ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(omnitraj_fuzzers ${name})
endfunction()

add_custom_target(omnitraj_fuzzers)
omnitraj_fuzzer(fuzz_problem_reader)
omnitraj_fuzzer(fuzz_trajectory_reader)
omnitraj_fuzzer(fuzz_plan)
omnitraj_fuzzer(fuzz_export)
# The map reader belongs to the front end (frontend/obstacle_map.hpp).
if(TARGET omnitraj_frontend AND EXISTS ${PROJECT_SOURCE_DIR}/frontend/obstacle_map.hpp)
  omnitraj_fuzzer(fuzz_map_reader)
  omnitraj_fuzzer(fuzz_world_reader)
endif()

# Every input of every seed corpus, including each input a fuzzer once failed on (kept as
# corpus/<target>/regression-*), runs once in ctest of this build: fuzzer findings stay
# regression tests, under the same sanitizers.
if(OMNITRAJ_BUILD_TESTS)
  enable_testing()
  foreach(target fuzz_problem_reader fuzz_trajectory_reader fuzz_plan fuzz_export
                 fuzz_map_reader fuzz_world_reader)
    if(TARGET ${target})
      add_test(NAME ${target}_corpus
               COMMAND ${target} -runs=0 -timeout=120 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    endif()
  endforeach()
endif()
