#include "pneumarm/control/plugin_library.hpp"

#include <dlfcn.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <set>
#include <system_error>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

// a parameter's name is a YAML key of the schema's kind: lower case, digits, '_'
bool IsKeyName(const char* name) {
  if (name == nullptr || !std::islower(static_cast<unsigned char>(name[0]))) return false;
  for (const char* c = name; *c != '\0'; ++c) {
    if (!std::islower(static_cast<unsigned char>(*c)) &&
        !std::isdigit(static_cast<unsigned char>(*c)) && *c != '_') {
      return false;
    }
  }
  return true;
}

}  // namespace

PluginLibrary::PluginLibrary(std::filesystem::path path, void* handle)
    : path_(std::move(path)), handle_(handle) {}

PluginLibrary::~PluginLibrary() { dlclose(handle_); }

std::shared_ptr<const PluginLibrary> PluginLibrary::Open(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(file + ": no such controller plugin (a shared library file)");
  }
  // a path without a '/' would be searched for on the library path: made explicit
  const std::string opened = path.has_parent_path() ? file : "./" + file;
  dlerror();
  void* handle = dlopen(opened.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError(file + ": not a loadable controller plugin: " +
                     (why != nullptr ? why : "dlopen failed"));
  }
  // owned from here on: an error below closes it
  std::shared_ptr<PluginLibrary> library(new PluginLibrary(path, handle));
  const auto fail = [&](const std::string& what) {
    throw InputError(file + ": " + what);
  };
  dlerror();
  void* symbol = dlsym(handle, PNEUMARM_PLUGIN_ENTRY_NAME);
  if (symbol == nullptr) {
    fail(std::string("no entry point ") + PNEUMARM_PLUGIN_ENTRY_NAME +
         " (a plugin exports it with PNEUMARM_CONTROLLER_PLUGIN, control/controller_plugin.hpp)");
  }
  pneumarm_plugin_entry entry = nullptr;
  static_assert(sizeof entry == sizeof symbol, "a function pointer as wide as an object pointer");
  std::memcpy(&entry, &symbol, sizeof entry);
  const pneumarm_plugin_table* table = entry();
  if (table == nullptr) fail(std::string(PNEUMARM_PLUGIN_ENTRY_NAME) + " returned no table");
  if (table->abi_version != PNEUMARM_PLUGIN_ABI_VERSION) {
    fail("built for the plugin ABI version " + std::to_string(table->abi_version) +
         ", this pneumarm loads version " + std::to_string(PNEUMARM_PLUGIN_ABI_VERSION) +
         " (rebuild it against this pneumarm's control/plugin_abi.h)");
  }
  if (table->name == nullptr || table->name[0] == '\0') fail("its table has no name");
  const std::string law = std::string("plugin '") + table->name + "': ";
  if (!table->create || !table->reset || !table->step || !table->destroy) {
    fail(law + "its table lacks one of create, reset, step, destroy");
  }
  if (table->param_count > 0 && table->params == nullptr) {
    fail(law + "declares " + std::to_string(table->param_count) + " parameters and no array");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < table->param_count; ++i) {
    const pneumarm_plugin_param& p = table->params[i];
    if (!IsKeyName(p.name)) {
      fail(law + "parameter " + std::to_string(i) +
           ": its name must be a lower-case key (letters, digits, '_')");
    }
    if (!names.insert(p.name).second) fail(law + "parameter '" + p.name + "' declared twice");
    if (p.unit == nullptr || p.doc == nullptr) {
      fail(law + "parameter '" + p.name + "': unit and doc must be texts (\"\" for none)");
    }
    if (!(std::isfinite(p.min) && std::isfinite(p.max) && p.min <= p.default_value &&
          p.default_value <= p.max)) {
      fail(law + "parameter '" + p.name + "': its range [" + MessageNumber(p.min) + ", " +
           MessageNumber(p.max) + "] must be finite and hold its default " +
           MessageNumber(p.default_value));
    }
  }
  library->table_ = table;
  return library;
}

}  // namespace pneumarm::control
