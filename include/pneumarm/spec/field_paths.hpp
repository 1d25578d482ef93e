#pragma once
// The schema's keys by dotted path ("pneumatics.valve.dead_zone_fraction"): every
// declared key of a struct listed with its declaration and current value (the sweep's
// variable paths, the model cache's key, the key table, the differences between two
// profiles), and one key set by path through the one reader's checks.

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/spec/field.hpp"
#include "pneumarm/spec/yaml_reader.hpp"

namespace pneumarm::spec {

enum class FieldKind { kNumber, kInteger, kSeed, kChoice, kText, kRaw };

// one key of a struct, as declared
struct FlatField {
  std::string path;                  // dotted, from the struct's top
  Key key;                           // its declaration
  FieldKind kind = FieldKind::kNumber;
  std::vector<std::string> choices;  // kChoice: the names
  std::string value;                 // its value as the writer writes it
  bool changes_model = false;        // inside a section written into the compiled model
  std::string section_doc;           // the doc of the section holding it
  // the key's UsedWhen (field.hpp): empty for a key every run reads; else the setting
  // under which it is read, and whether the visited object has that setting
  std::string used_when;
  bool in_use = true;
};

// the visitor behind Flatten
class FieldLister {
 public:
  explicit FieldLister(std::vector<FlatField>* out) : out_(out) {}

  void Number(const Key& k, double& value, Follows = {}) {
    Add(k, FieldKind::kNumber, {}, RoundTripNumber(value));
  }
  void Integer(const Key& k, int& value) {
    Add(k, FieldKind::kInteger, {}, std::to_string(value));
  }
  void Seed(const Key& k, std::uint64_t& value) {
    Add(k, FieldKind::kSeed, {}, std::to_string(value));
  }
  void Choice(const Key& k, const std::vector<std::string>& names, int& index) {
    Add(k, FieldKind::kChoice, names, names[index]);
  }
  void Text(const Key& k, std::string& value) { Add(k, FieldKind::kText, {}, value); }
  void OptionalNumber(const Key& k, bool& present, double& value) {
    Add(k, FieldKind::kNumber, {}, present ? RoundTripNumber(value) : std::string());
  }
  void Raw(const Key& k, RawYaml&) { Add(k, FieldKind::kRaw, {}, ""); }
  void UsedWhen(bool in_use, const char* condition) {
    out_->back().in_use = in_use;
    out_->back().used_when = condition;
  }
  template <class Body>
  void Section(const SectionKey& k, Body&& body) {
    const std::string outer_prefix = prefix_;
    const bool outer_model = model_;
    const std::string outer_doc = doc_;
    prefix_ += std::string(k.name) + ".";
    model_ = model_ || k.changes_model;
    doc_ = k.doc;
    body(*this);
    prefix_ = outer_prefix;
    model_ = outer_model;
    doc_ = outer_doc;
  }
  // an optional section's keys are listed whether or not it is present
  template <class Body>
  void OptionalSection(const SectionKey& k, bool&, Body&& body) {
    Section(k, body);
  }

 private:
  void Add(const Key& k, FieldKind kind, std::vector<std::string> choices, std::string value) {
    out_->push_back({prefix_ + k.name, k, kind, std::move(choices), std::move(value),
                     model_ || k.changes_model, doc_, "", true});
  }
  std::vector<FlatField>* out_;
  std::string prefix_;
  bool model_ = false;
  std::string doc_;
};

// every declared key of `object`, in declaration order
template <class T>
std::vector<FlatField> Flatten(T object) {
  std::vector<FlatField> fields;
  FieldLister lister(&fields);
  Visit(lister, object);
  return fields;
}

// a key of `object` set to another value than its default although `object` does not
// use it (its UsedWhen is false): the path, the value and the setting it needs
struct UnusedKey {
  std::string path;
  std::string value;
  std::string used_when;
};

// every such key of `object`, in declaration order (a key left at its default changes
// nothing and cannot be told from an absent one)
template <class T>
std::vector<UnusedKey> UnusedKeys(const T& object) {
  const std::vector<FlatField> set = Flatten(object);
  const std::vector<FlatField> defaults = Flatten(T{});
  std::vector<UnusedKey> unused;
  for (std::size_t i = 0; i < set.size() && i < defaults.size(); ++i) {
    if (set[i].in_use || set[i].value == defaults[i].value) continue;
    unused.push_back({set[i].path, set[i].value, set[i].used_when});
  }
  return unused;
}

// the visitor behind SetField: reads the one key at `path` from a one-key mapping
class FieldSetter {
 public:
  FieldSetter(std::string path, config::YamlSection* single)
      : path_(std::move(path)), single_(single) {}

  // the number set is given; a number that follows it and is not given takes its value
  void Number(const Key& k, double& value, Follows follows = {}) {
    if (Match(k)) {
      set_before_ = value;
      YamlReader(*single_).Number(Renamed(k), value);
      if (follows.given != nullptr) *follows.given = true;
      set_ = &value;
      return;
    }
    if (follows.key != nullptr && follows.key == set_ && follows.given != nullptr &&
        !*follows.given && value == set_before_) {
      value = *follows.key;
    }
  }
  void Integer(const Key& k, int& value) {
    if (Match(k)) YamlReader(*single_).Integer(Renamed(k), value);
  }
  void Seed(const Key& k, std::uint64_t& value) {
    if (Match(k)) YamlReader(*single_).Seed(Renamed(k), value);
  }
  void Choice(const Key& k, const std::vector<std::string>& names, int& index) {
    if (Match(k)) YamlReader(*single_).Choice(Renamed(k), names, index);
  }
  void Text(const Key& k, std::string& value) {
    if (Match(k)) YamlReader(*single_).Text(Renamed(k), value);
  }
  void OptionalNumber(const Key& k, bool& present, double& value) {
    if (Match(k)) YamlReader(*single_).OptionalNumber(Renamed(k), present, value);
  }
  // a structured part is no single value: a sweep cannot set it
  void Raw(const Key& k, RawYaml&) {
    if (Match(k)) single_->Fail(path_, "a structured part, not one value: set it in the file");
  }
  void UsedWhen(bool, const char*) {}
  template <class Body>
  void Section(const SectionKey& k, Body&& body) {
    const std::string outer = prefix_;
    prefix_ += std::string(k.name) + ".";
    if (path_.compare(0, prefix_.size(), prefix_) == 0) body(*this);
    prefix_ = outer;
  }
  // setting a key of an optional section makes it present
  template <class Body>
  void OptionalSection(const SectionKey& k, bool& present, Body&& body) {
    const bool before = found_;
    Section(k, body);
    if (found_ && !before) present = true;
  }

  bool found() const { return found_; }

 private:
  bool Match(const Key& k) {
    if (prefix_ + k.name != path_) return false;
    found_ = true;
    return true;
  }
  // the one-key mapping holds the value under the whole path
  Key Renamed(const Key& k) const {
    Key r = k;
    r.name = path_.c_str();
    return r;
  }
  std::string path_;
  config::YamlSection* single_;
  std::string prefix_;
  bool found_ = false;
  const double* set_ = nullptr;  // the number set, once visited
  double set_before_ = 0.0;      // its value before
};

// sets the key at `path` of `object` to `value` (a YAML scalar), checked as the reader
// checks it; `origin` names the file the value comes from in messages. Throws
// InputError if the path is not a key of `object` or the value is refused.
template <class T>
void SetField(T& object, const std::string& path, const YAML::Node& value,
              const std::string& origin) {
  YAML::Node single(YAML::NodeType::Map);
  single[path] = value;
  config::YamlSection section(single, origin, "");
  FieldSetter setter(path, &section);
  Visit(setter, object);
  if (!setter.found()) section.Fail(path, "not a key of the schema (docs/keys.md lists them)");
}

// a value for one key: its path in the schema (docs/keys.md; in a run, a robot profile's
// keys as robot.<key>) and its value as YAML (a scalar, or a flow list)
struct KeyValue {
  std::string path;
  YAML::Node value;
};

// values given for some keys (a sweep's case, `--set` on the command line) and where
// they come from, for messages ("sweep.yaml", "--set")
struct KeyValues {
  std::vector<KeyValue> values;
  std::string origin;
};

// each value of `set` set on `object` by SetField, in order
template <class T>
void SetFields(T& object, const KeyValues& set) {
  for (const KeyValue& kv : set.values) SetField(object, kv.path, kv.value, set.origin);
}

}  // namespace pneumarm::spec
