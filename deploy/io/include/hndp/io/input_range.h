// Ceilings on every size a user types (config fields, CLI flags, dataset
// fields), checked before any allocation or work. One message shape for all:
// "must be in [lo, hi], got v" (docs/FORMATS.md, "Ceilings").
#pragma once

#include <string>

namespace hndp::io {

// "" when lo <= v <= hi (and v is finite), else "must be in [lo, hi], got v".
std::string OutOfRange(double v, double lo, double hi);

// The fewest digits that read back as `v` ("0.02", "1e+06").
std::string ShortNumber(double v);

}  // namespace hndp::io
