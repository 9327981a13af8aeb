// Test library that is a valid shared library but not an omnitraj plugin (no entry point).
extern "C" __attribute__((visibility("default"))) int not_an_omnitraj_plugin() { return 42; }
