#pragma once
// The one writer of the schema: a visitor (field.hpp) that emits every declared key
// through yaml-cpp's emitter, numbers at full precision (RoundTripNumber), each key
// with its unit, its source and its kind (paper, assumption, setting) as a comment.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pneumarm/spec/field.hpp"

namespace pneumarm::spec {

// notes by dotted key path (e.g. "pneumatics.friction.coulomb_n": "fitted by pneumarm
// calibrate"): written in a key's comment in place of its kind
using KeyNotes = std::map<std::string, std::string>;

class YamlWriter {
 public:
  YamlWriter(YAML::Emitter& out, const KeyNotes& notes) : out_(&out), notes_(&notes) {}

  void Number(const Key& k, double& value, Follows follows = {});
  void Integer(const Key& k, int& value);
  void Seed(const Key& k, std::uint64_t& value);
  void Choice(const Key& k, const std::vector<std::string>& names, int& index);
  void Text(const Key& k, std::string& value);
  void OptionalNumber(const Key& k, bool& present, double& value);
  void Raw(const Key& k, RawYaml& value);
  void UsedWhen(bool, const char*) {}  // every key is written, used or not

  template <class Body>
  void Section(const SectionKey& k, Body&& body) {
    *out_ << YAML::Key << k.name << YAML::Value << YAML::Comment(k.doc) << YAML::BeginMap;
    const std::string outer = prefix_;
    prefix_ += std::string(k.name) + ".";
    body(*this);
    prefix_ = outer;
    *out_ << YAML::EndMap;
  }

  template <class Body>
  void OptionalSection(const SectionKey& k, bool& present, Body&& body) {
    if (present) Section(k, body);
  }

 private:
  void Scalar(const Key& k, const std::string& text);
  YAML::Emitter* out_;
  const KeyNotes* notes_;
  std::string prefix_;  // the dotted path of the section being written
};

// `object` (a struct with a Visit overload) as a YAML document opened by `header`
// (comment lines, written without their '#')
template <class T>
std::string WriteYaml(T object, const std::vector<std::string>& header,
                      const KeyNotes& notes = {}) {
  YAML::Emitter out;
  out.SetIndent(2);
  std::string head;
  for (const std::string& line : header) head += line.empty() ? "#\n" : "# " + line + "\n";
  out << YAML::BeginMap;
  YamlWriter writer(out, notes);
  Visit(writer, object);
  out << YAML::EndMap;
  return head + (head.empty() ? "" : "\n") + out.c_str() + "\n";
}

}  // namespace pneumarm::spec
