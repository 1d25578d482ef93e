#include "pneumarm/config/yaml_section.hpp"

#include <cmath>
#include <map>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/config/printable_text.hpp"
#include "pneumarm/config/yaml_document.hpp"

namespace pneumarm::config {
namespace {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + PrintableText(node.Scalar()) + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

std::string Line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

const char* RangeText(Range range) {
  switch (range) {
    case Range::kAny:
      return "a finite number";
    case Range::kPositive:
      return "a positive number";
    case Range::kNonNegative:
      return "a non-negative number";
    case Range::kFraction:
      return "a number in [0, 1)";
  }
  return "a number";
}

bool InRange(double v, Range range) {
  switch (range) {
    case Range::kAny:
      return true;
    case Range::kPositive:
      return v > 0.0;
    case Range::kNonNegative:
      return v >= 0.0;
    case Range::kFraction:
      return v >= 0.0 && v < 1.0;
  }
  return false;
}

std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// what yaml-cpp parses but a configuration must not hold, refused with the key path
// and line: keys that are not plain strings (`? [a, b]`), merge keys (`<<`, which
// yaml-cpp keeps as an ordinary key), a key given twice (yaml-cpp would keep the
// first), control characters in keys or values
void CheckStructure(const YAML::Node& node, const std::string& origin, const std::string& path) {
  const auto fail = [&](const std::string& where, const std::string& what, const YAML::Node& at) {
    throw InputError(origin + ": " + (where.empty() ? "" : where + ": ") + what + Line(at));
  };
  if (node.IsScalar()) {
    if (HasControlCharacters(node.Scalar())) {
      fail(path, "control characters in the value '" + PrintableText(node.Scalar()) + "'", node);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckStructure(node[i], origin, path + "[" + std::to_string(i) + "]");
    }
  } else if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        fail(path, "a key must be a plain name, got " + Describe(kv.first) + " (a complex key)",
             kv.first);
      }
      const std::string& key = kv.first.Scalar();
      if (HasControlCharacters(key)) {
        fail(path, "control characters in the key '" + PrintableText(key) + "'", kv.first);
      }
      if (key == "<<" && kv.first.Tag() != "!") {
        fail(Child(path, key),
             "YAML merge keys are not supported: write the merged keys out in full", kv.first);
      }
      const auto [seen, inserted] = first_line.emplace(key, kv.first.Mark().line + 1);
      if (!inserted) {
        fail(Child(path, key),
             "key given twice (first on line " + std::to_string(seen->second) + ")", kv.first);
      }
      CheckStructure(kv.second, origin, Child(path, key));
    }
  }
}

}  // namespace

YamlSection YamlSection::LoadFile(const std::filesystem::path& file) {
  return LoadString(ReadInputFile(file, "YAML file"), PrintableText(file.string()));
}

YamlSection YamlSection::LoadString(const std::string& text, const std::string& origin) {
  const YAML::Node root = ParseYaml(text, origin);
  if (!root.IsMap()) {
    throw InputError(origin + ": expected a mapping of keys at the top level, got " +
                     Describe(root));
  }
  CheckStructure(root, origin, "");
  return YamlSection(root, origin, "");
}

YamlSection::YamlSection(YAML::Node node, std::string origin, std::string path)
    : node_(std::move(node)), origin_(std::move(origin)), path_(std::move(path)) {}

bool YamlSection::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

bool YamlSection::IsScalar(const std::string& key) const {
  return Has(key) && node_[key].IsScalar();
}

std::string YamlSection::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlSection::Fail(const std::string& key, const std::string& message) const {
  std::string where;
  if (Has(key)) where = Line(node_[key]);
  throw InputError(origin_ + ": " + KeyPath(key) + ": " + message + where);
}

YAML::Node YamlSection::Get(const std::string& key) {
  consumed_.insert(key);
  if (!Has(key)) Fail(key, "missing required key");
  return node_[key];
}

double YamlSection::Number(const std::string& key, Range range, const std::string& unit) {
  const YAML::Node node = Get(key);
  const std::string expected =
      std::string(RangeText(range)) + (unit.empty() ? "" : " [" + unit + "]");
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    Fail(key, "expected " + expected + ", got " + Describe(node));
  }
  if (!std::isfinite(value) || !InRange(value, range)) {
    Fail(key, "expected " + expected + ", got " + node.Scalar());
  }
  return value;
}

double YamlSection::Number(const std::string& key, double default_value, Range range,
                           const std::string& unit) {
  consumed_.insert(key);
  return Has(key) ? Number(key, range, unit) : default_value;
}

int YamlSection::Integer(const std::string& key, int default_value, int min_value, int max_value) {
  consumed_.insert(key);
  if (!Has(key)) return default_value;
  const YAML::Node node = node_[key];
  long long value = 0;
  const std::string expected =
      "an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, value) || value < min_value ||
      value > max_value) {
    Fail(key, "expected " + expected + ", got " + Describe(node));
  }
  return static_cast<int>(value);
}

bool YamlSection::Boolean(const std::string& key, bool default_value) {
  consumed_.insert(key);
  if (!Has(key)) return default_value;
  const YAML::Node node = node_[key];
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    Fail(key, "expected true or false, got " + Describe(node));
  }
  return value;
}

std::string YamlSection::String(const std::string& key) {
  const YAML::Node node = Get(key);
  if (!node.IsScalar() || node.Scalar().empty()) {
    Fail(key, "expected a non-empty string, got " + Describe(node));
  }
  return node.Scalar();
}

std::string YamlSection::String(const std::string& key, const std::string& default_value) {
  consumed_.insert(key);
  return Has(key) ? String(key) : default_value;
}

std::string YamlSection::Choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string value = String(key);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "expected one of {" + list + "}, got '" + value + "'");
}

std::string YamlSection::Choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& default_value) {
  consumed_.insert(key);
  return Has(key) ? Choice(key, choices) : default_value;
}

std::vector<double> YamlSection::Numbers(const std::string& key, Range range,
                                         const std::string& unit) {
  const YAML::Node node = Get(key);
  if (!node.IsSequence()) Fail(key, "expected a list of numbers, got " + Describe(node));
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    double v = 0.0;
    const std::string expected =
        std::string(RangeText(range)) + (unit.empty() ? "" : " [" + unit + "]");
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], v) || !std::isfinite(v) ||
        !InRange(v, range)) {
      Fail(key,
           "item " + std::to_string(i) + ": expected " + expected + ", got " + Describe(node[i]));
    }
    values.push_back(v);
  }
  return values;
}

YamlSection YamlSection::Section(const std::string& key) {
  const YAML::Node node = Get(key);
  if (!node.IsMap()) Fail(key, "expected a mapping of keys, got " + Describe(node));
  return YamlSection(node, origin_, KeyPath(key));
}

YamlSection YamlSection::OptionalSection(const std::string& key) {
  consumed_.insert(key);
  if (!Has(key)) return YamlSection(YAML::Node(YAML::NodeType::Map), origin_, KeyPath(key));
  return Section(key);
}

std::vector<std::string> YamlSection::Strings(const std::string& key) {
  const YAML::Node node = Get(key);
  if (!node.IsSequence() || node.size() == 0) {
    Fail(key, "expected a non-empty list of values, got " + Describe(node));
  }
  std::vector<std::string> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar() || node[i].Scalar().empty()) {
      Fail(key, "item " + std::to_string(i) + ": expected a plain value, got " + Describe(node[i]));
    }
    values.push_back(node[i].Scalar());
  }
  return values;
}

std::vector<YamlSection> YamlSection::List(const std::string& key) {
  const YAML::Node node = Get(key);
  if (!node.IsSequence()) Fail(key, "expected a list, got " + Describe(node));
  std::vector<YamlSection> items;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!node[i].IsMap()) {
      throw InputError(origin_ + ": " + item_path + ": expected a mapping of keys, got " +
                       Describe(node[i]) + Line(node[i]));
    }
    items.emplace_back(node[i], origin_, item_path);
  }
  return items;
}

YAML::Node YamlSection::Raw(const std::string& key) {
  consumed_.insert(key);
  if (!Has(key)) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

void YamlSection::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (consumed_.count(key) == 0) {
      throw InputError(origin_ + ": " + KeyPath(key) + ": unknown key" + Line(kv.first));
    }
  }
}

std::filesystem::path YamlSection::Directory() const {
  return std::filesystem::path(origin_).parent_path();
}

std::filesystem::path YamlSection::ResolvePath(const std::string& key) {
  std::filesystem::path p(String(key));
  if (p.is_relative()) p = Directory() / p;
  return p.lexically_normal();
}

}  // namespace pneumarm::config
