#include "hndp/io/utc_clock.h"

#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace hndp::io {

std::string FormatUtc(std::int64_t seconds_since_epoch, int ms) {
  const std::time_t s = static_cast<std::time_t>(seconds_since_epoch);
  std::tm t{};
  ::gmtime_r(&s, &t);
  char buf[96];  // roomy: the compiler cannot bound the int fields
  if (ms < 0)
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", t.tm_year + 1900, t.tm_mon + 1,
                  t.tm_mday, t.tm_hour, t.tm_min, t.tm_sec);
  else
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", t.tm_year + 1900,
                  t.tm_mon + 1, t.tm_mday, t.tm_hour, t.tm_min, t.tm_sec, ms);
  return buf;
}

std::string UtcNow() {
  std::int64_t t = std::time(nullptr);
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH")) t = std::strtoll(e, nullptr, 10);
  return FormatUtc(t);
}

std::string UtcNowMilliseconds() {
  timespec ts;
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return FormatUtc(ts.tv_sec, static_cast<int>(ts.tv_nsec / 1000000));
}

}  // namespace hndp::io
