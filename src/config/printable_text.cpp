#include "pneumarm/config/printable_text.hpp"

#include <algorithm>
#include <cstdio>

namespace pneumarm::config {
namespace {

bool IsControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

}  // namespace

bool HasControlCharacters(const std::string& text) {
  return std::any_of(text.begin(), text.end(), IsControl);
}

std::string PrintableText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (!IsControl(c)) {
      out += c;
      continue;
    }
    char escaped[5];
    std::snprintf(escaped, sizeof(escaped), "\\x%02x", static_cast<unsigned char>(c));
    out += escaped;
  }
  return out;
}

}  // namespace pneumarm::config
