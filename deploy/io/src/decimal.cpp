#include "hndp/io/decimal.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace hndp::io {

bool ParseDecimal(std::string_view text, double* value) {
  size_t a = 0, b = text.size();
  while (a < b && (text[a] == ' ' || text[a] == '\t')) ++a;
  while (b > a && (text[b - 1] == ' ' || text[b - 1] == '\t' || text[b - 1] == '\r')) --b;
  const std::string s(text.substr(a, b - a));
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok =
        (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
    if (!ok) return false;  // hex digits, "inf", "nan", spaces inside
  }
  char* stop = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &stop);
  if (stop != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

}  // namespace hndp::io
