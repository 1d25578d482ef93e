// The plugin loader: the example plugin's table read through dlopen; a missing file, a
// file that is no library, a library without the entry point, one of another ABI
// version and one declaring a parameter twice each refused with a message naming the
// file and what is wrong.

#include "pneumarm/control/plugin_library.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

// the message Open() refuses `path` with
std::string Refusal(const std::filesystem::path& path) {
  try {
    PluginLibrary::Open(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLibrary, TheExampleDeclaresItsNameAndParameters) {
  const auto library = PluginLibrary::Open(PNEUMARM_EXAMPLE_PLUGIN);
  const pneumarm_plugin_table& t = library->table();
  EXPECT_EQ(t.abi_version, PNEUMARM_PLUGIN_ABI_VERSION);
  EXPECT_STREQ(t.name, "pva_ff_example");
  ASSERT_EQ(t.param_count, 2u);
  EXPECT_STREQ(t.params[0].name, "gain_scale");
  EXPECT_EQ(t.params[0].default_value, 1.0);
  EXPECT_STREQ(t.params[1].name, "feedforward_scale");
  EXPECT_EQ(t.params[1].min, 0.0);
  EXPECT_EQ(library->path(), std::filesystem::path(PNEUMARM_EXAMPLE_PLUGIN));
}

TEST(PluginLibrary, RefusesWhatIsNoPluginNamingTheFile) {
  const std::string missing = "/nonexistent/libnothing.so";
  EXPECT_EQ(Refusal(missing).rfind(missing + ": no such controller plugin", 0), 0u)
      << Refusal(missing);

  const std::filesystem::path text =
      std::filesystem::path(::testing::TempDir()) / "plugin_library_test_not_a_library.so";
  std::ofstream(text) << "not an ELF file\n";
  EXPECT_EQ(Refusal(text).rfind(text.string() + ": not a loadable controller plugin", 0), 0u)
      << Refusal(text);
  std::filesystem::remove(text);

  const std::string no_entry = Refusal(PNEUMARM_TEST_PLUGIN_NO_ENTRY);
  EXPECT_EQ(no_entry.rfind(std::string(PNEUMARM_TEST_PLUGIN_NO_ENTRY) +
                               ": no entry point pneumarm_controller_plugin",
                           0),
            0u)
      << no_entry;
}

TEST(PluginLibrary, RefusesAnotherAbiVersionBeforeReadingTheTable) {
  // the table holds only its version: reading further would dereference null names
  const std::string message = Refusal(PNEUMARM_TEST_PLUGIN_OTHER_ABI);
  EXPECT_NE(message.find(std::string(PNEUMARM_TEST_PLUGIN_OTHER_ABI) + ": built for the plugin ABI "
                         "version " + std::to_string(PNEUMARM_PLUGIN_ABI_VERSION + 1) +
                         ", this pneumarm loads version " +
                         std::to_string(PNEUMARM_PLUGIN_ABI_VERSION)),
            std::string::npos)
      << message;
}

TEST(PluginLibrary, RefusesAMalformedTableNamingWhatIsWrong) {
  const std::string message = Refusal(PNEUMARM_TEST_PLUGIN_TWICE_DECLARED);
  EXPECT_EQ(message, std::string(PNEUMARM_TEST_PLUGIN_TWICE_DECLARED) +
                         ": plugin 'twice_declared': parameter 'gain' declared twice");
}

}  // namespace
}  // namespace pneumarm::control
