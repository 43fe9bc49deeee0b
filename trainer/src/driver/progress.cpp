#include "driver/progress.h"

#include <cmath>
#include <cstdio>

namespace hndp::trainer::driver {

std::string FormatDuration(double s) {
  char b[32];
  if (s < 0 || !std::isfinite(s)) return "?";
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%dh%02dm", int(s / 3600), int(s / 60) % 60);
  else if (s >= 60)
    std::snprintf(b, sizeof b, "%dm%02ds", int(s / 60), int(s) % 60);
  else
    std::snprintf(b, sizeof b, "%ds", int(s));
  return b;
}

}  // namespace hndp::trainer::driver
