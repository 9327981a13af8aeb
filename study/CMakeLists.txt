# Studies at scale (docs/studies.md): the study file, building its problems, one isolated run,
# the results database (SQLite), the statistics and the report. Without SQLite
# (OMNITRAJ_WITH_SQLITE=OFF) the database and what reads it (analysis, export, report) are
# left out, and so are the study commands (app/CMakeLists.txt).
set(left_out "")
if(NOT OMNITRAJ_WITH_SQLITE)
  set(left_out sqlite.cpp results_db.cpp analysis.cpp export.cpp report.cpp)
endif()
omnitraj_layer(study DEPENDS core attitude penalties solvers plugins problem planner io frontend bench
               LEAVE_OUT ${left_out})
if(OMNITRAJ_WITH_SQLITE)
  target_link_libraries(omnitraj_study PUBLIC SQLite::SQLite3)
endif()
