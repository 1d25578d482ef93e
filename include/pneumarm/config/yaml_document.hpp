#pragma once
// The one way a YAML text becomes a tree (YamlSection, the sweep reader): bounded
// before the tree is built. yaml-cpp shares an anchored node among its aliases, and
// whoever walks the tree walks each alias in full, so nested anchors (`a: &a [x, x]`,
// `b: &b [*a, *a]`, `c: &c [*b, *b]` ...) make a few hundred bytes stand for billions
// of nodes and keep a reader busy for ever. The text is first read as YAML events
// (YAML::Parser), each alias counted at the full size of the node it stands for, and
// refused, naming the line, when its lists and mappings nest deeper than
// kMaxYamlDepth, when it stands for more than kMaxYamlNodes nodes, or when aliases
// make it more than kMaxYamlExpansion times as large as it is written. The reading
// polls the stop signals (InterruptionScope): SIGINT or SIGTERM ends it with
// Interrupted.

#include <yaml-cpp/yaml.h>

#include <string>

namespace pneumarm::config {

// lists and mappings inside each other: 64, more than ten times the deepest shipped
// file (5: a sweep's base experiment); an assumption, not a limit of YAML
inline constexpr int kMaxYamlDepth = 64;
// nodes (mappings, lists, keys and values) a document may stand for, aliases expanded:
// 100 000, over 800 times the largest shipped file (config/robot_rig.yaml, 119); an
// assumption, bounding the work of any walk of the tree to milliseconds
inline constexpr long kMaxYamlNodes = 100000;
// how many times its written nodes (each alias one) a document may stand for: 16, so
// that a block of defaults may be reused a dozen times while a document that expands
// far beyond its size is refused; an assumption
inline constexpr long kMaxYamlExpansion = 16;

// what the first document of `text` holds: its nodes as written (an alias counts one)
// and as they stand (an alias counts the nodes of its anchor), and its deepest nesting
struct YamlExtent {
  long written_nodes = 0;
  long expanded_nodes = 0;
  int depth = 0;
};

// the extent of the first document of `text`, read as events without building the
// tree; throws InputError "<origin>: ..." naming the line for a document beyond the
// bounds above, an alias inside the node it names, or text that is not YAML, and
// Interrupted for a stop signal
YamlExtent MeasureYaml(const std::string& text, const std::string& origin);

// the tree of the first document of `text` once MeasureYaml accepted it (InputError
// as there; an empty text is a null node)
YAML::Node ParseYaml(const std::string& text, const std::string& origin);

}  // namespace pneumarm::config
