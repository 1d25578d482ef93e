#pragma once
// The one exception type for bad input: a malformed or out-of-range configuration, a
// missing file, an unknown name, and an out-of-range argument of any library call
// (a std::invalid_argument, so that code catching the standard type sees it too). The
// command line turns it into one message on stderr and exit code 2
// (kInputErrorExitCode).
//
// An OptionError is the InputError about one field of a library call's options (for
// example DeployOptions::response_timeout_s): it names the field, so that a front end
// that sets the field from a flag can name the flag instead (src/cli does), and the
// library's own messages never assume a command line.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace pneumarm {

// exit code of every command for bad input
inline constexpr int kInputErrorExitCode = 2;

// a number as an input error's message writes it (%g: 6 significant digits)
inline std::string MessageNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// `value` as a message compares it with `limit`: %g, or as many more significant digits
// (up to 17) as it takes to tell the two apart, so that "1.9998 s, needs 2 s" never
// reads "2 s, needs 2 s"
inline std::string MessageNumberBeside(double value, double limit) {
  char text[32];
  char other[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    std::snprintf(other, sizeof other, "%.*g", digits, limit);
    if (std::string(text) != other) break;
  }
  return text;
}

// bad user input; what() names the file, the key and what was expected
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

// bad value of one option field; what() is "<context>: <option> <problem>", or
// "<option> <problem>" without a context
class OptionError : public InputError {
 public:
  // `context`: who refuses (e.g. "deploy"; may be empty); `option`: the field's name in
  // its options struct (e.g. "response_timeout_s"); `problem`: what is wrong, in the
  // field's own units, written to follow the option's name
  OptionError(std::string context, std::string option, std::string problem)
      : InputError(Compose(context, option, problem)),
        context_(std::move(context)),
        option_(std::move(option)),
        problem_(std::move(problem)) {}

  const std::string& context() const { return context_; }
  const std::string& option() const { return option_; }
  const std::string& problem() const { return problem_; }

  // the message with `name` in place of the option's (a flag, for a command line)
  std::string NamedAs(const std::string& name) const { return Compose(context_, name, problem_); }

 private:
  static std::string Compose(const std::string& context, const std::string& option,
                             const std::string& problem) {
    return (context.empty() ? "" : context + ": ") + option + " " + problem;
  }

  std::string context_;
  std::string option_;
  std::string problem_;
};

}  // namespace pneumarm
