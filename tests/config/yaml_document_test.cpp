// The bounded reading of YAML. Its count of nodes, aliases expanded, is checked against
// an independent one (a walk of yaml-cpp's tree, which follows each alias in full) on
// documents with nested anchors; every shipped configuration is within the bounds; the
// alias bomb of nested anchors (a few hundred bytes standing for 9^9 nodes, which kept
// `run` busy for ever) is refused while it is being read, as are nesting beyond the
// depth, an alias inside its own anchor and aliases that multiply a document; a stop
// signal ends a parse with Interrupted; YamlSection and the sweep reader parse through it.

#include "pneumarm/config/yaml_document.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pneumarm/config/interruption.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

// the nodes a walk of the tree visits (aliases followed: yaml-cpp shares their node)
long WalkedNodes(const YAML::Node& node) {
  long n = 1;
  if (node.IsSequence()) {
    for (const auto& child : node) n += WalkedNodes(child);
  } else if (node.IsMap()) {
    for (const auto& kv : node) n += WalkedNodes(kv.first) + WalkedNodes(kv.second);
  }
  return n;
}

// `levels` lines of nested anchors, each a list of `width` aliases of the line before
// (the first, `width` scalars `lol`): it stands for about width^levels nodes
std::string NestedAnchors(int levels, int width) {
  std::string text;
  for (int level = 0; level < levels; ++level) {
    const std::string name(1, static_cast<char>('a' + level));
    const std::string item = level == 0 ? "lol" : "*" + std::string(1, static_cast<char>('a' + level - 1));
    text += name + ": &" + name + " [";
    for (int k = 0; k < width; ++k) text += (k > 0 ? "," : "") + item;
    text += "]\n";
  }
  return text;
}

// the message of the InputError `parse` throws (empty if none)
template <typename F>
std::string ErrorOf(F parse) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeasureYaml, CountsEachAliasAtItsAnchorsSizeAsAWalkOfTheTreeDoes) {
  for (const std::string& text :
       {std::string("a: &a [x, x]\nb: [*a, *a]\n"), NestedAnchors(3, 4), NestedAnchors(4, 3),
        std::string("d: &d {k: 1, l: [1, 2, {m: &m n}]}\ne: *d\nf: [*d, *m, *d]\n"),
        std::string("plain: {a: 1, b: [1, 2, 3]}\n")}) {
    const YamlExtent extent = MeasureYaml(text, "t.yaml");
    EXPECT_EQ(extent.expanded_nodes, WalkedNodes(YAML::Load(text))) << text;
  }
  // by hand: map, a, [x, x] (3), b, [*a, *a] (1 + 2 x 3)
  const YamlExtent small = MeasureYaml("a: &a [x, x]\nb: [*a, *a]\n", "t.yaml");
  EXPECT_EQ(small.written_nodes, 9);
  EXPECT_EQ(small.expanded_nodes, 13);
  EXPECT_EQ(small.depth, 2);
}

TEST(MeasureYaml, EveryShippedConfigurationIsWithinTheBounds) {
  long most_nodes = 0;
  int deepest = 0;
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(PNEUMARM_SOURCE_DIR "/config")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const YamlExtent extent = MeasureYaml(text.str(), entry.path().string());
    most_nodes = std::max(most_nodes, extent.expanded_nodes);
    deepest = std::max(deepest, extent.depth);
    ++files;
  }
  EXPECT_GT(files, 10);
  EXPECT_LT(most_nodes * 100, kMaxYamlNodes);
  EXPECT_LT(deepest * 10, kMaxYamlDepth);
  std::printf("%d files: at most %ld nodes, %d deep\n", files, most_nodes, deepest);
}

TEST(MeasureYaml, TheAliasBombIsRefusedWhileItIsRead) {
  // nine lines of nine aliases each: 9^9 = 387 million nodes in about 300 bytes
  const std::string bomb = NestedAnchors(9, 9);
  EXPECT_LT(bomb.size(), 400u);
  const std::string message = ErrorOf([&] { MeasureYaml(bomb, "bomb.yaml"); });
  EXPECT_NE(message.find("bomb.yaml: line 6: the document stands for more than 100000 nodes"),
            std::string::npos)
      << message;
  // the tree is never built nor walked: YamlSection refuses it the same way
  EXPECT_EQ(ErrorOf([&] { YamlSection::LoadString(bomb, "bomb.yaml"); }), message);
  // five lines (74 738 nodes from 56 written) are beyond the expansion, not the count
  const std::string five = ErrorOf([] { MeasureYaml(NestedAnchors(5, 9), "five.yaml"); });
  EXPECT_NE(five.find("five.yaml: its aliases make the document"), std::string::npos) << five;
  EXPECT_NE(five.find("more than 16 times its size"), std::string::npos) << five;
}

TEST(MeasureYaml, ReusedDefaultsPassAndAliasesThatMultiplyTheDocumentDoNot) {
  // a block of 31 nodes reused: 10 times passes (7.7 times its written size), 40
  // times does not (17 times)
  std::string block = "defaults: &d [";
  for (int k = 0; k < 30; ++k) block += (k > 0 ? "," : "") + std::to_string(k);
  block += "]\n";
  const auto uses = [&](int n) {
    std::string text = block + "uses: [";
    for (int k = 0; k < n; ++k) text += (k > 0 ? "," : "") + std::string("*d");
    return text + "]\n";
  };
  const YamlExtent ten = MeasureYaml(uses(10), "ten.yaml");
  EXPECT_LT(ten.expanded_nodes, kMaxYamlExpansion * ten.written_nodes);
  EXPECT_NE(ErrorOf([&] { MeasureYaml(uses(40), "forty.yaml"); }).find("16 times"),
            std::string::npos);
}

TEST(MeasureYaml, NestingBeyondTheDepthIsRefusedNamingTheLine) {
  const auto flow = [](int depth) {
    return "a: " + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "\n";
  };
  // the top mapping is one level: depth - 1 lists inside it
  EXPECT_EQ(MeasureYaml(flow(kMaxYamlDepth), "ok.yaml").depth, kMaxYamlDepth);
  const std::string deep = ErrorOf([&] { MeasureYaml(flow(kMaxYamlDepth + 1), "deep.yaml"); });
  EXPECT_EQ(deep, "deep.yaml: line 1: lists and mappings nested more than 64 deep; a "
                  "configuration nests a few levels");
  // 20 000 levels: yaml-cpp's own guard said "bad file (line 1)"; now the same message
  EXPECT_EQ(ErrorOf([] { MeasureYaml("a: " + std::string(20000, '['), "deep.yaml"); }), deep);
  // block mappings, one per line: the line of the 65th
  std::string block = "k0:\n";
  for (int level = 1; level <= kMaxYamlDepth; ++level) {
    block += std::string(2 * level, ' ') + "k" + std::to_string(level) + ":\n";
  }
  block += std::string(2 * (kMaxYamlDepth + 1), ' ') + "end\n";
  const std::string message = ErrorOf([&] { MeasureYaml(block, "block.yaml"); });
  EXPECT_NE(message.find("block.yaml: line 65: lists and mappings nested more than 64 deep"),
            std::string::npos)
      << message;
}

TEST(MeasureYaml, AnAliasInsideItsOwnAnchorIsRefused) {
  const std::string message = ErrorOf([] { MeasureYaml("a: &a [1, *a]\n", "self.yaml"); });
  EXPECT_NE(message.find("self.yaml: line 1: an alias inside the node its anchor names"),
            std::string::npos)
      << message;
}

TEST(MeasureYaml, TextThatIsNotYamlNamesTheLine) {
  EXPECT_EQ(ErrorOf([] { ParseYaml("a: 1\nb: [1, 2\n", "bad.yaml"); }).rfind("bad.yaml: not valid YAML: ", 0),
            0u);
  EXPECT_NE(ErrorOf([] { ParseYaml("a: *nowhere\n", "bad.yaml"); }).find("(line 1)"),
            std::string::npos);
}

TEST(ParseYaml, AStopSignalEndsTheParseWithInterrupted) {
  const InterruptionScope scope;
  EXPECT_TRUE(ParseYaml("a: 1\n", "t.yaml").IsMap());
  ASSERT_EQ(std::raise(SIGTERM), 0);
  for (const std::string& text : {std::string("a: 1\n"), NestedAnchors(9, 9)}) {
    try {
      YamlSection::LoadString(text, "t.yaml");
      ADD_FAILURE() << "parsed after SIGTERM: " << text;
    } catch (const Interrupted& e) {
      EXPECT_EQ(e.exit_code(), 143);
    }
  }
}

}  // namespace
}  // namespace pneumarm::config
