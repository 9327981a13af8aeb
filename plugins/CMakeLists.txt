# The plugin layer: the plugin API (the one header a plugin includes), the loader and the
# registration of the built-ins. The subfolders are example and test plugins, built as outside
# projects would build them (in_tree.cmake, included once libomnitraj exists).
omnitraj_layer(plugins DEPENDS core attitude penalties solvers)
