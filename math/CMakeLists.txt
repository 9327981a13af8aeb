# Numerical building blocks: MINCO, convex polytopes, the decision maps, convex hulls.
omnitraj_layer(math DEPENDS core)

# Convex hulls through Qhull (libqhull-dev). One target with it, so that the shared library
# (made of every layer's objects) links it as well.
find_package(Qhull REQUIRED)
add_library(omnitraj_math_deps INTERFACE)
target_link_libraries(omnitraj_math_deps INTERFACE Qhull::qhullcpp Qhull::qhull_r)
target_link_libraries(omnitraj_math PUBLIC omnitraj_math_deps)
