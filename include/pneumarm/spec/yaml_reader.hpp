#pragma once
// The one reader of the schema: a visitor (field.hpp) that reads each declared key from
// a YAML mapping, checks it against its range and leaves the struct's default where
// the key is absent. Unknown keys are refused when a section is finished. Messages name
// the file, the dotted key, the line, the range and its reason.

#include <cstdint>
#include <string>
#include <vector>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/spec/field.hpp"

namespace pneumarm::spec {

class YamlReader {
 public:
  explicit YamlReader(config::YamlSection& section) : section_(&section) {}

  void Number(const Key& k, double& value, Follows follows = {});
  void Integer(const Key& k, int& value);
  void Seed(const Key& k, std::uint64_t& value);
  void Choice(const Key& k, const std::vector<std::string>& names, int& index);
  void Text(const Key& k, std::string& value);
  void OptionalNumber(const Key& k, bool& present, double& value);
  void Raw(const Key& k, RawYaml& value);
  void UsedWhen(bool, const char*) {}  // reported after the read (UnusedKeys)

  template <class Body>
  void Section(const SectionKey& k, Body&& body) {
    config::YamlSection child =
        k.required ? section_->Section(k.name) : section_->OptionalSection(k.name);
    YamlReader reader(child);
    body(reader);
    child.Finish();
  }

  template <class Body>
  void OptionalSection(const SectionKey& k, bool& present, Body&& body) {
    present = section_->Has(k.name);
    if (!present) {
      section_->OptionalSection(k.name);  // marks the key as read
      return;
    }
    Section(k, body);
  }

  config::YamlSection& section() { return *section_; }

 private:
  config::YamlSection* section_;
};

// reads every key of `object` (a struct with a Visit overload) from `section` and
// finishes it
template <class T>
void ReadInto(config::YamlSection& section, T& object) {
  YamlReader reader(section);
  Visit(reader, object);
  section.Finish();
}

}  // namespace pneumarm::spec
