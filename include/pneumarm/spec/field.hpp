#pragma once
// The declaration of one key of the schema: its YAML name, unit, physical range (with
// the reason for it), what it is and where its value comes from. Every key of a robot
// profile and of an experiment is declared once, in the Visit functions of
// robot_profile.hpp and experiment_spec.hpp; the reader, the writer, the key table of
// docs/keys.md and the paths a sweep may vary are visitors over those declarations.
//
// A visitor is a class with these members (yaml_reader.hpp is the reference):
//   void Number(const Key& k, double& value, Follows follows = {});
//   void Integer(const Key& k, int& value);
//   void Seed(const Key& k, std::uint64_t& value);
//   void Choice(const Key& k, const std::vector<std::string>& names, int& index);
//   void Text(const Key& k, std::string& value);             // a name or a path
//   void OptionalNumber(const Key& k, bool& present, double& value);  // absent: another source
//   void Raw(const Key& k, RawYaml& value);  // a structured part read when resolved
//   template <class Body> void Section(const SectionKey& k, Body&& body);
//   template <class Body> void OptionalSection(const SectionKey& k, bool& present, Body&& body);
//   void UsedWhen(bool in_use, const char* condition);  // of the key declared just before
// where Body is called with the visitor of the section's keys (`body(v)`). A number
// whose absence means "as another key" (a symmetric valve's second dead zone) passes
// that key's value and its own presence flag as `Follows` (below).
//
// A key that a run reads only under some setting (a flexible belt's stiffness, a supply
// line's volume) is followed by `v.UsedWhen(<that setting holds>, "<the setting>")`,
// evaluated on the object being visited: the lister records it (FlatField::in_use), the
// key table prints it, and UnusedKeys (field_paths.hpp) finds every key set to another
// value than its default that the object does not use.

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace pneumarm::spec {

// where a key's value comes from
enum class Origin {
  kPaper,       // the seed paper (Table 1, its text)
  kAssumption,  // an assumption, its source in the key's doc
  kSetting,     // a choice of the run or the model class, not a fact about the rig
};

// one key: numbers and integers hold their values within [min, max] (inclusive)
struct Key {
  const char* name;          // the YAML key
  const char* unit;          // "" for a name or a dimensionless count
  double min;                // the physical range
  double max;
  const char* range_reason;  // why the range ends where it does
  const char* doc;           // what it is and where its default comes from
  Origin origin;
  bool required = false;       // the reader refuses a file without it
  bool changes_model = false;  // written into the compiled MuJoCo model
};

// a part of a file that is not a declared key (an experiment's trajectories and
// open-loop schedule): kept as the parsed YAML, with its lines, read when the document
// is resolved (spec/experiment_spec.hpp)
struct RawYaml {
  // undefined when absent (a default-constructed YAML::Node is a defined null)
  YAML::Node node{YAML::NodeType::Undefined};
};

// of a number whose absence from a file means "as another key" (the P->B dead zone of a
// symmetric valve, dead_zone_negative_fraction): the key it follows and a flag in the
// struct, whether the number was given. The reader sets the flag from the file (absent:
// the number takes the other's value); SetField sets it when the number itself is set
// and, while it is not given, sets the number with the key it follows; the writer leaves
// a number that is not given and equals the other out, so a profile written again
// follows too. A struct edited in memory (Python's setters) thus holds what the file
// with the same keys would: the flag is the file's absence, not a guess from values
struct Follows {
  const double* key = nullptr;  // the value the number takes while not given
  bool* given = nullptr;        // whether the number was given (by a file or a setter)
};

// a mapping of keys
struct SectionKey {
  const char* name;
  const char* doc;
  bool required;        // the reader refuses a file without it
  bool changes_model;   // its keys are written into the compiled MuJoCo model
};

// "Table 1", "assumption", "setting"
const char* OriginName(Origin origin);

// the range as text, e.g. "[1e-05, 0.1] m^2"
std::string RangeText(const Key& k);

// an enumeration visited as one of `names`: the visitor sees the index of `value`
template <class V, class E>
void Choice(V& v, const Key& k, E& value, std::initializer_list<std::pair<const char*, E>> names) {
  std::vector<std::string> list;
  int index = 0;
  for (const auto& [name, e] : names) {
    if (e == value) index = static_cast<int>(list.size());
    list.emplace_back(name);
  }
  v.Choice(k, list, index);
  value = (names.begin() + index)->second;
}

// the shortest decimal text that reads back as exactly `value` (e.g. "6.7e-03" for
// 6.7e-3, "0.45" for 0.45): the one number format of written profiles and experiments
std::string RoundTripNumber(double value);

}  // namespace pneumarm::spec
