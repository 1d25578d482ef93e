#pragma once
// Checked reading of YAML configuration into plain structs. Every read names the
// file and the dotted key path in its error message; unknown keys are rejected by
// Finish(), so a typo never becomes a silent default.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace pneumarm::config {

// constraint on a number read from YAML
enum class Range {
  kAny,          // any finite number
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kFraction,     // in [0, 1)
};

// one YAML mapping with the file and key path it came from
class YamlSection {
 public:
  // parses a file; throws InputError if it is missing or not valid YAML
  static YamlSection LoadFile(const std::filesystem::path& file);
  // parses text (tests, embedded defaults); `origin` stands for the file name
  static YamlSection LoadString(const std::string& text, const std::string& origin);

  YamlSection(YAML::Node node, std::string origin, std::string path);

  bool Has(const std::string& key) const;
  // true when `key` holds a plain value (not a mapping or a list)
  bool IsScalar(const std::string& key) const;

  // numbers: finite, within `range`; `expected` describes the unit, e.g. "Pa"
  double Number(const std::string& key, Range range, const std::string& unit);
  double Number(const std::string& key, double default_value, Range range,
                const std::string& unit);
  int Integer(const std::string& key, int default_value, int min_value, int max_value);
  bool Boolean(const std::string& key, bool default_value);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& default_value);
  // one of `choices`; anything else is an error listing them
  std::string Choice(const std::string& key, const std::vector<std::string>& choices);
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& default_value);
  std::vector<double> Numbers(const std::string& key, Range range, const std::string& unit);
  // a list of plain values (numbers or names) as written, e.g. values a caller passes on
  std::vector<std::string> Strings(const std::string& key);

  // a nested mapping (required, or empty when absent)
  YamlSection Section(const std::string& key);
  YamlSection OptionalSection(const std::string& key);
  // a sequence of mappings
  std::vector<YamlSection> List(const std::string& key);
  // the value of `key` as parsed (undefined when absent), marked as read: a structured
  // part its caller reads later through a YamlSection of its own
  YAML::Node Raw(const std::string& key);

  // throws InputError naming the first key that no read consumed
  void Finish() const;

  // throws InputError "<origin>: <path.key>: <message>"
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  const std::string& origin() const { return origin_; }
  // the directory of the file, for resolving relative paths inside it
  std::filesystem::path Directory() const;
  std::filesystem::path ResolvePath(const std::string& key);

 private:
  YAML::Node Get(const std::string& key);
  std::string KeyPath(const std::string& key) const;

  YAML::Node node_;
  std::string origin_;
  std::string path_;
  std::set<std::string> consumed_;
};

}  // namespace pneumarm::config
