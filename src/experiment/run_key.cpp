#include "pneumarm/experiment/run_key.hpp"

#include <algorithm>
#include <cctype>
#include <tuple>

namespace pneumarm::experiment {

bool RunKey::operator<(const RunKey& other) const {
  return std::tie(mass_case, controller) < std::tie(other.mass_case, other.controller);
}

bool RunKey::operator==(const RunKey& other) const {
  return mass_case == other.mass_case && controller == other.controller;
}

const std::vector<std::string>& PaperMassCases() {
  static const std::vector<std::string> cases = {"86.5", "134", "180.5", "variable"};
  return cases;
}

const std::vector<RunKey>& PaperRunKeys() {
  static const std::vector<RunKey> keys = {
      {"variable", "ppva"}, {"variable", "spva"}, {"86.5", "ppva"},  {"86.5", "spva"},
      {"134", "ppva"},      {"134", "spva"},      {"180.5", "ppva"}, {"180.5", "spva"}};
  return keys;
}

bool IsPaperRun(const RunKey& key) {
  const auto& keys = PaperRunKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::string ControllerLabel(const std::string& controller) {
  std::string label = controller;
  for (char& c : label) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return label;
}

std::string Describe(const RunKey& key) {
  const std::string mass = key.mass_case == "variable" ? "variable mass" : key.mass_case + " kg";
  return mass + ", " + ControllerLabel(key.controller);
}

}  // namespace pneumarm::experiment
