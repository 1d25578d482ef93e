#include "pneumarm/spec/yaml_reader.hpp"

#include <cmath>

namespace pneumarm::spec {

void YamlReader::Number(const Key& k, double& value, Follows follows) {
  const bool given = section_->Has(k.name);
  if (follows.given != nullptr) *follows.given = given;
  if (!given) {
    section_->Number(k.name, 0.0, config::Range::kAny, k.unit);  // marks the key as read
    if (follows.key != nullptr) value = *follows.key;
    return;
  }
  const double read = section_->Number(k.name, config::Range::kAny, k.unit);
  if (!(read >= k.min && read <= k.max)) {
    section_->Fail(k.name, "expected a number in " + RangeText(k) + " (" + k.range_reason +
                               "), got " + RoundTripNumber(read));
  }
  value = read;
}

void YamlReader::OptionalNumber(const Key& k, bool& present, double& value) {
  present = section_->Has(k.name);
  Number(k, value);
}

void YamlReader::Text(const Key& k, std::string& value) {
  value = k.required ? section_->String(k.name) : section_->String(k.name, value);
}

void YamlReader::Raw(const Key& k, RawYaml& value) {
  if (k.required && !section_->Has(k.name)) section_->Fail(k.name, "missing required key");
  value.node = section_->Raw(k.name);
}

void YamlReader::Integer(const Key& k, int& value) {
  value = section_->Integer(k.name, value, static_cast<int>(k.min), static_cast<int>(k.max));
}

void YamlReader::Seed(const Key& k, std::uint64_t& value) {
  value = static_cast<std::uint64_t>(section_->Integer(
      k.name, static_cast<int>(value), static_cast<int>(k.min), static_cast<int>(k.max)));
}

void YamlReader::Choice(const Key& k, const std::vector<std::string>& names, int& index) {
  const std::string chosen =
      k.required ? section_->Choice(k.name, names) : section_->Choice(k.name, names, names[index]);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == chosen) index = static_cast<int>(i);
  }
}

}  // namespace pneumarm::spec
