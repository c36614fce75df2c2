// Text from input (a capture's paths, a parser's complaint, a controller's reply) as it may reach a
// terminal: control characters and bytes that are not UTF-8 written as escapes (\n, \x1b, ...), so
// no escape sequence acts and no forged line starts; at most `max_bytes`, the rest counted.
#pragma once

#include <string>
#include <string_view>

namespace beamgrasp {

inline constexpr size_t kMaxMessageBytes = 1000;

std::string printable(std::string_view text, size_t max_bytes = kMaxMessageBytes);

// A number from input as a message shows it: 6 significant digits ("1e+300", not 300 digits).
std::string number_text(double value);

}  // namespace beamgrasp
