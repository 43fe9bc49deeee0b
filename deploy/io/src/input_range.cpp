#include "hndp/io/input_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hndp::io {

std::string ShortNumber(double v) {
  char buf[64];
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {  // integers in full
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  for (int p = 1; p <= 17; ++p) {  // fewest digits that read back the same
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", p, v);
    if (std::strtod(b, nullptr) == v) return b;
  }
  return buf;
}

std::string OutOfRange(double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return {};
  return "must be in [" + ShortNumber(lo) + ", " + ShortNumber(hi) + "], got " + ShortNumber(v);
}

}  // namespace hndp::io
