// User text inside an error line: "column 2 'j1' is not a number ('abc')".
// A cell can be a 10 MB run of digits or UTF-16 bytes; the one error line
// stays one short, printable line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hndp::io {

// 'text' in single quotes, bytes outside printable ASCII and UTF-8 as \xNN,
// cut after `max_chars` with "..." and the full size: '1111...' (10000000 bytes).
std::string Quoted(std::string_view text, std::size_t max_chars = 40);

}  // namespace hndp::io
