#include "hndp/io/comma_list.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "hndp/io/error.h"

namespace hndp::io {

std::vector<std::string> SplitCommaList(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  for (const std::string& item : SplitCommaList(text)) {
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() || errno == ERANGE || !std::isfinite(v))
      throw InputError(what + ": item " + std::to_string(out.size() + 1) + " ('" + item +
                       "') is not a finite number");
    out.push_back(v);
  }
  return out;
}

}  // namespace hndp::io
