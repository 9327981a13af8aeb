# JSON files: reading with one clear error, atomic writing; meshes through assimp.
omnitraj_layer(io DEPENDS core math state attitude penalties solvers plugins problem planner)

# Meshes through assimp (libassimp-dev). One target with it, so that the shared library (made
# of every layer's objects) links it as well.
find_package(assimp REQUIRED)
add_library(omnitraj_io_deps INTERFACE)
target_link_libraries(omnitraj_io_deps INTERFACE assimp::assimp)
target_link_libraries(omnitraj_io PUBLIC omnitraj_io_deps)
