#pragma once
// Which plant `pneumarm deploy --plant URL` drives: "sim" (the MuJoCo simulation in
// process) or "modbus-tcp://HOST:PORT" (a valve/sensor I/O unit, or `pneumarm emulate`).

#include <string>

namespace pneumarm::io {

// a parsed plant URL
struct PlantUrl {
  enum class Kind { kSim, kModbusTcp };
  Kind kind = Kind::kSim;
  std::string host;  // modbus-tcp only: a name or an IPv4/IPv6 address
  int port = 0;      // modbus-tcp only: 1..65535
};

// parses a plant URL; throws OptionError (option "plant") naming the URL and the
// accepted forms
PlantUrl ParsePlantUrl(const std::string& url);

// parses "HOST:PORT" (a listen or connect address); throws OptionError naming `option`
// (the field or flag that gave the text); port 0 is accepted when allow_port_zero (bind
// to any free port)
PlantUrl ParseHostPort(const std::string& text, const std::string& option, bool allow_port_zero);

}  // namespace pneumarm::io
