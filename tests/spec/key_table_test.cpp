#include "pneumarm/spec/key_table.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace pneumarm::spec {
namespace {

TEST(KeyTable, DocsKeysMdIsTheTableOfTheDeclarations) {
  std::ifstream in(std::string(PNEUMARM_SOURCE_DIR) + "/docs/keys.md");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), KeyTableMarkdown())
      << "docs/keys.md is stale: regenerate it with `build/bin/pneumarm keys > docs/keys.md`";
}

TEST(KeyTable, EveryKeyOfTheShippedProfileIsARow) {
  const std::string table = KeyTableMarkdown();
  for (const char* path :
       {"`pneumatics.valve.dead_zone_fraction`", "`pneumatics.loop_delay.valve_command_s`",
        "`belt.stiffness_n_per_m`", "`sensors.seed`", "`controller_design.dead_zone_estimate_v`"}) {
    EXPECT_NE(table.find(path), std::string::npos) << path;
  }
}

}  // namespace
}  // namespace pneumarm::spec
