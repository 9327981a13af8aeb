add_library(omnitraj SHARED
  $<TARGET_OBJECTS:omnitraj_attitude> $<TARGET_OBJECTS:omnitraj_math> $<TARGET_OBJECTS:omnitraj_core>
  $<TARGET_OBJECTS:omnitraj_penalties> $<TARGET_OBJECTS:omnitraj_solvers>
  $<TARGET_OBJECTS:omnitraj_io> $<TARGET_OBJECTS:omnitraj_frontend>)
target_include_directories(omnitraj PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# The backends' libraries are the shared library's own business: the installed package
# (cmake/omnitrajInstall.cmake) exports only what its headers need.
target_link_libraries(omnitraj PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:omnitraj_solver_deps> ${CMAKE_DL_LIBS})

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(app_sources)
  add_executable(omnitraj_cli ${app_sources})
  set_target_properties(omnitraj_cli PROPERTIES OUTPUT_NAME omnitraj)
  target_link_libraries(omnitraj_cli PRIVATE omnitraj CLI11::CLI11)
endif()
