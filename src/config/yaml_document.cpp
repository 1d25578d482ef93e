#include "pneumarm/config/yaml_document.hpp"

#include <algorithm>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "pneumarm/config/interruption.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

// events between two polls of the stop signals
constexpr long kPollEvents = 4096;

// counts the nodes of the event stream, each alias at the size of its anchor's node
class ExtentCounter final : public YAML::EventHandler {
 public:
  explicit ExtentCounter(const std::string& origin) : origin_(origin) {}

  const YamlExtent& extent() const { return extent_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto size = sizes_.find(anchor);
    if (size == sizes_.end()) {
      // yaml-cpp refuses an unknown anchor itself; this one is still open: the alias
      // would make the node contain itself, a walk that never ends
      Fail(mark, "an alias inside the node its anchor names (the node would contain itself)");
    }
    Count(mark, 1, size->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct OpenNode {
    YAML::anchor_t anchor;
    long expanded_before;  // expanded nodes counted before it
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& what) const {
    throw InputError(origin_ + ": line " + std::to_string(mark.line + 1) + ": " + what);
  }

  void Count(const YAML::Mark& mark, long written, long expanded) {
    extent_.written_nodes += written;
    extent_.expanded_nodes += expanded;
    if (extent_.expanded_nodes > kMaxYamlNodes) {
      Fail(mark, "the document stands for more than " + std::to_string(kMaxYamlNodes) +
                     " nodes once its aliases are expanded (" +
                     std::to_string(extent_.written_nodes) +
                     " written so far); a configuration holds a few hundred");
    }
    if (++events_ % kPollEvents == 0) ThrowIfInterrupted();
  }

  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Count(mark, 1, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }

  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(open_.size()) >= kMaxYamlDepth) {
      Fail(mark, "lists and mappings nested more than " + std::to_string(kMaxYamlDepth) +
                     " deep; a configuration nests a few levels");
    }
    open_.push_back({anchor, extent_.expanded_nodes});
    extent_.depth = std::max(extent_.depth, static_cast<int>(open_.size()));
    Count(mark, 1, 1);
  }

  void Close() {
    const OpenNode node = open_.back();
    open_.pop_back();
    if (node.anchor != YAML::NullAnchor) {
      sizes_[node.anchor] = extent_.expanded_nodes - node.expanded_before;
    }
  }

  const std::string& origin_;
  YamlExtent extent_;
  long events_ = 0;
  std::vector<OpenNode> open_;
  // the expanded size of each anchored node once it is complete
  std::unordered_map<YAML::anchor_t, long> sizes_;
};

[[noreturn]] void NotYaml(const std::string& origin, const YAML::Exception& e) {
  throw InputError(origin + ": not valid YAML: " + e.msg + " (line " +
                   std::to_string(e.mark.line + 1) + ")");
}

}  // namespace

YamlExtent MeasureYaml(const std::string& text, const std::string& origin) {
  ThrowIfInterrupted();
  std::istringstream stream(text);
  ExtentCounter counter(origin);
  try {
    YAML::Parser parser(stream);
    parser.HandleNextDocument(counter);
  } catch (const YAML::Exception& e) {
    NotYaml(origin, e);
  }
  const YamlExtent& extent = counter.extent();
  if (extent.expanded_nodes > kMaxYamlExpansion * extent.written_nodes) {
    throw InputError(origin + ": its aliases make the document " +
                     std::to_string(extent.expanded_nodes) + " nodes from " +
                     std::to_string(extent.written_nodes) + " written, more than " +
                     std::to_string(kMaxYamlExpansion) +
                     " times its size: write the repeated parts out, or reuse them less");
  }
  return extent;
}

YAML::Node ParseYaml(const std::string& text, const std::string& origin) {
  MeasureYaml(text, origin);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    NotYaml(origin, e);
  }
}

}  // namespace pneumarm::config
