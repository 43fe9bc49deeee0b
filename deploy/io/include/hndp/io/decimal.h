// Numbers people write in CSV cells and comma lists: decimal only. strtod
// alone also reads hex ("0x10" is 16 rad), "inf" and "nan".
#pragma once

#include <string_view>

namespace hndp::io {

// True and *value for a finite decimal number ("-0.785", "1e-3", "+5"; blanks
// around it are ignored). False for "", hex, inf/nan, out of double's range
// (1e400, 1e-400) and anything after the number.
bool ParseDecimal(std::string_view text, double* value);

}  // namespace hndp::io
