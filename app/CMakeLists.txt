# The command-line program, on top of every layer. Without SQLite (OMNITRAJ_WITH_SQLITE=OFF)
# there are no study commands: they all read or write a results database.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT OMNITRAJ_WITH_SQLITE)
  list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_study.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cmd_study_report.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cmd_study_tools.cpp)
endif()
if(app_sources)
  add_executable(omnitraj_cli ${app_sources})
  set_target_properties(omnitraj_cli PROPERTIES OUTPUT_NAME omnitraj)
  target_link_libraries(omnitraj_cli PRIVATE omnitraj CLI11::CLI11)
endif()
