#include "pneumarm/spec/yaml_writer.hpp"

namespace pneumarm::spec {

void YamlWriter::Scalar(const Key& k, const std::string& text) {
  std::string comment = k.unit[0] != '\0' ? std::string("[") + k.unit + "] " : std::string();
  const auto note = notes_->find(prefix_ + k.name);
  comment += std::string(k.doc) + " (" +
             (note != notes_->end() ? note->second : std::string(OriginName(k.origin))) + ")";
  *out_ << YAML::Key << k.name << YAML::Value << text << YAML::Comment(comment);
}

void YamlWriter::Number(const Key& k, double& value, Follows follows) {
  // a number that follows another is absent from the file while it does
  if (follows.key != nullptr && follows.given != nullptr && !*follows.given &&
      value == *follows.key) {
    return;
  }
  Scalar(k, RoundTripNumber(value));
}

void YamlWriter::Integer(const Key& k, int& value) { Scalar(k, std::to_string(value)); }

void YamlWriter::Seed(const Key& k, std::uint64_t& value) { Scalar(k, std::to_string(value)); }

void YamlWriter::Choice(const Key& k, const std::vector<std::string>& names, int& index) {
  Scalar(k, names[index]);
}

void YamlWriter::Text(const Key& k, std::string& value) {
  if (!value.empty()) Scalar(k, value);
}

void YamlWriter::OptionalNumber(const Key& k, bool& present, double& value) {
  if (present) Scalar(k, RoundTripNumber(value));
}

void YamlWriter::Raw(const Key& k, RawYaml& value) {
  if (!value.node.IsDefined()) return;
  *out_ << YAML::Key << k.name << YAML::Value << YAML::Comment(k.doc) << value.node;
}

}  // namespace pneumarm::spec
