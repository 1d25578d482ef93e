#include "pneumarm/io/hw/plant_url.hpp"

#include <cctype>

#include "pneumarm/input_error.hpp"

namespace pneumarm::io {
namespace {

constexpr const char* kModbusScheme = "modbus-tcp://";

// HOST:PORT or [ADDRESS]:PORT into `url`; the reason in `why` when it is not one
bool SplitHostPort(const std::string& text, bool allow_port_zero, PlantUrl* url, std::string* why) {
  std::string host;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      *why = "expected [ADDRESS]:PORT";
      return false;
    }
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) {
      *why = "expected HOST:PORT";
      return false;
    }
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (host.empty()) {
    *why = "the host is empty";
    return false;
  }
  const char* range =
      allow_port_zero ? "the port must be a number 0..65535" : "the port must be a number 1..65535";
  bool digits = !port.empty() && port.size() <= 5;
  for (char c : port) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  const int number = digits ? std::stoi(port) : -1;
  if (number < 0 || number > 65535 || (number == 0 && !allow_port_zero)) {
    *why = range;
    return false;
  }
  url->kind = PlantUrl::Kind::kModbusTcp;
  url->host = host;
  url->port = number;
  return true;
}

}  // namespace

PlantUrl ParseHostPort(const std::string& text, const std::string& option, bool allow_port_zero) {
  PlantUrl url;
  std::string why;
  if (!SplitHostPort(text, allow_port_zero, &url, &why)) {
    throw OptionError("", option, "\"" + text + "\": " + why);
  }
  return url;
}

PlantUrl ParsePlantUrl(const std::string& url) {
  if (url == "sim") return PlantUrl{};
  const std::string scheme = kModbusScheme;
  if (url.compare(0, scheme.size(), scheme) != 0) {
    throw OptionError(
        "", "plant",
        "\"" + url + "\": unknown plant, expected \"sim\" or \"modbus-tcp://HOST:PORT\"");
  }
  PlantUrl parsed;
  std::string why;
  if (!SplitHostPort(url.substr(scheme.size()), false, &parsed, &why)) {
    throw OptionError("", "plant", "\"" + url + "\": " + why + " (modbus-tcp://HOST:PORT)");
  }
  return parsed;
}

}  // namespace pneumarm::io
