#include "pneumarm/spec/field.hpp"

#include <charconv>
#include <cstdio>

namespace pneumarm::spec {

const char* OriginName(Origin origin) {
  switch (origin) {
    case Origin::kPaper:
      return "paper";
    case Origin::kAssumption:
      return "assumption";
    case Origin::kSetting:
      return "setting";
  }
  return "";
}

std::string RoundTripNumber(double value) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string RangeText(const Key& k) {
  std::string text = "[" + RoundTripNumber(k.min) + ", " + RoundTripNumber(k.max) + "]";
  if (k.unit[0] != '\0') text += std::string(" ") + k.unit;
  return text;
}

}  // namespace pneumarm::spec
