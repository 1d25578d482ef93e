// The comparison file's keys as declared: the case counts refuse what no comparison has,
// naming the file and the key; the shipped comparisons read back as written.

#include "pneumarm/spec/comparison_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/yaml_reader.hpp"
#include "pneumarm/spec/yaml_writer.hpp"

namespace pneumarm::spec {
namespace {

TEST(ComparisonFile, TheCaseKeysRefuseWhatNoComparisonHas) {
  int integers = 0;
  for (const FlatField& f : Flatten(ComparisonFile{})) {
    if (f.kind != FieldKind::kInteger) continue;
    ++integers;
    for (const char* bad : {"-1", "1.5", "1e7", ".nan", "many"}) {
      ComparisonFile c;
      try {
        SetField(c, f.path, YAML::Node(bad), "cmp.yaml");
        ADD_FAILURE() << f.path << " accepted " << bad;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cmp.yaml: " + f.path + ": "), std::string::npos)
            << e.what();
      }
    }
    ComparisonFile c;
    SetField(c, f.path, YAML::Node("200"), "cmp.yaml");
    EXPECT_GT(std::string(f.key.range_reason).size(), 5u) << f.path;
  }
  EXPECT_EQ(integers, 2);  // cases, trace_case
}

TEST(ComparisonFile, ShippedComparisonsWriteReadWriteByteIdentical) {
  for (const char* name : {"variable_uncertainty.yaml", "rig_variable_uncertainty.yaml"}) {
    config::YamlSection root = config::YamlSection::LoadFile(
        std::string(PNEUMARM_SOURCE_DIR) + "/config/comparisons/" + name);
    ComparisonFile c;
    ReadInto(root, c);
    EXPECT_EQ(c.cases, 200) << name;
    ASSERT_TRUE(c.controllers.node.IsSequence()) << name;
    EXPECT_EQ(c.controllers.node.size(), 6u) << name;
    const std::string written = WriteYaml(c, {});
    config::YamlSection again = config::YamlSection::LoadString(written, name);
    ComparisonFile back;
    ReadInto(again, back);
    EXPECT_EQ(WriteYaml(back, {}), written) << name;
  }
}

}  // namespace
}  // namespace pneumarm::spec
