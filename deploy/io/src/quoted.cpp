#include "hndp/io/quoted.h"

#include <cstdio>

namespace hndp::io {

std::string Quoted(std::string_view text, std::size_t max_chars) {
  std::string out = "'";
  const std::size_t shown = text.size() > max_chars ? max_chars : text.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    // Printable ASCII and the bytes of UTF-8 sequences are kept; control
    // bytes (NUL ends a C string, ESC moves the terminal) are escaped.
    if ((c >= 0x20 && c < 0x7F) || c >= 0x80) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (shown < text.size()) out += "...";
  out += "'";
  if (shown < text.size()) out += " (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace hndp::io
