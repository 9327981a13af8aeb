# The plugin layer: the plugin API (the one header a plugin includes), the loader and the
# registration of the built-ins. The example plugins are outside projects in examples/plugins/,
# the test plugins are in tests/plugins/.
omnitraj_layer(plugins DEPENDS core attitude penalties solvers)
