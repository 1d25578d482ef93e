#pragma once
// A controller plugin's shared library (control/plugin_abi.h), opened with dlopen: the
// file exists, it loads, it exports PNEUMARM_PLUGIN_ENTRY_NAME, its table is of this
// build's ABI version and well formed (a name, the four functions, each parameter
// named once with min <= default <= max). The library stays loaded while an Open()'s
// result (or a controller built from it) lives; its table's texts live as long.

#include <filesystem>
#include <memory>

#include "pneumarm/control/plugin_abi.h"

namespace pneumarm::control {

class PluginLibrary {
 public:
  // loads `path` (dlopen, RTLD_NOW | RTLD_LOCAL) and checks its table; throws
  // InputError naming the file and what is wrong (missing, not a loadable library, no
  // entry point, another ABI version, a malformed table)
  static std::shared_ptr<const PluginLibrary> Open(const std::filesystem::path& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const pneumarm_plugin_table& table() const noexcept { return *table_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  PluginLibrary(std::filesystem::path path, void* handle);
  std::filesystem::path path_;
  void* handle_;
  const pneumarm_plugin_table* table_ = nullptr;
};

}  // namespace pneumarm::control
