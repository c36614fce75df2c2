#include "engine/core/printable_text.hpp"

#include <cstdio>

namespace beamgrasp {

namespace {

// The length of the valid UTF-8 sequence starting at s[i] (1 to 4), or 0 when it is not one.
size_t utf8_length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xc0) != 0x80) return 0;
  if (n == 2 && c < 0xc2) return 0;                                  // overlong
  if (n == 3 && c == 0xe0 && b(i + 1) < 0xa0) return 0;              // overlong
  if (n == 3 && c == 0xed && b(i + 1) >= 0xa0) return 0;             // surrogate
  if (n == 4 && (c > 0xf4 || (c == 0xf0 && b(i + 1) < 0x90) || (c == 0xf4 && b(i + 1) >= 0x90))) return 0;
  if (n == 2 && c == 0xc2 && b(i + 1) < 0xa0) return 0;              // C1 control (U+0080-U+009F)
  return n;
}

std::string hex(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "\\x%02x", c);
  return buf;
}

}  // namespace

std::string printable(std::string_view text, size_t max_bytes) {
  std::string out;
  size_t i = 0;
  for (; i < text.size() && out.size() < max_bytes;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n", ++i;
    else if (c == '\r') out += "\\r", ++i;
    else if (c == '\t') out += "\\t", ++i;
    else if (c == '\\' && i + 1 < text.size() && text[i + 1] == 'x') out += "\\\\", ++i;  // no forged escapes
    else if (c < 0x20 || c == 0x7f) out += hex(c), ++i;
    else if (const size_t n = utf8_length(text, i); n > 0) out.append(text.substr(i, n)), i += n;
    else out += hex(c), ++i;
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes in all)";
  return out;
}

std::string number_text(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

}  // namespace beamgrasp
