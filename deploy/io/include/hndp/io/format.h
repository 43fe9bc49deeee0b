// printf into a std::string, for report lines and messages.
#pragma once

#include <string>

namespace hndp::io {

// At most 511 characters (longer output is cut).
std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace hndp::io
