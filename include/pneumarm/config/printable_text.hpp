#pragma once
// Names taken from the input (keys, values, file names) as they may appear in a
// message: control characters never reach the terminal raw.

#include <string>

namespace pneumarm::config {

// true when `text` holds a control character (below 0x20, or 0x7f)
bool HasControlCharacters(const std::string& text);

// `text` with each control character written as \xNN (e.g. "a\x1b[2Jb")
std::string PrintableText(const std::string& text);

}  // namespace pneumarm::config
