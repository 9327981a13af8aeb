// Test plugin built "for another omnitraj": its entry point returns only what every plugin ABI
// shares (the ABI version first, then, for this ABI, the omnitraj version). Compiled twice by
// plugins/CMakeLists.txt: with another ABI version, and with this ABI but another version.
// Deliberately does not include plugins/plugin_api.hpp: an old plugin would not have this one.
// Its own struct has the same name as ours (as another omnitraj's would), so the entry point's
// type is the one the loader calls through; only the layout behind the first member differs.
#include <cstdint>

struct omnitraj_plugin_info {
  std::uint32_t abi_version;
  const char* omnitraj_version;
  const char* layout;
  const char* name;
  void* register_plugin;
};

extern "C" __attribute__((visibility("default"))) const omnitraj_plugin_info*
omnitraj_plugin_entry() {
  static const omnitraj_plugin_info info{FOREIGN_ABI, FOREIGN_VERSION, "", "foreign", nullptr};
  return &info;
}
