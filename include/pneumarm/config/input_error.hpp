#pragma once
// The one exception type for bad user input: a malformed or out-of-range
// configuration, a missing file, an unknown name. The command line turns it into
// one message on stderr and exit code 2 (kInputErrorExitCode).

#include <stdexcept>
#include <string>

namespace pneumarm {

// exit code of every command for bad input
inline constexpr int kInputErrorExitCode = 2;

// bad user input; what() names the file, the key and what was expected
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace pneumarm
