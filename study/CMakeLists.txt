# Studies at scale (docs/studies.md): the study file, building its problems, one isolated run,
# the results database (SQLite), the statistics and the report.
omnitraj_layer(study DEPENDS core attitude penalties solvers plugins problem planner io frontend bench)
target_link_libraries(omnitraj_study PUBLIC SQLite::SQLite3)
