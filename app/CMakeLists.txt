# The command-line program, on top of every layer.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(app_sources)
  add_executable(omnitraj_cli ${app_sources})
  set_target_properties(omnitraj_cli PROPERTIES OUTPUT_NAME omnitraj)
  target_link_libraries(omnitraj_cli PRIVATE omnitraj CLI11::CLI11)
endif()
