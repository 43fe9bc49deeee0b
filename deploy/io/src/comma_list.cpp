#include "hndp/io/comma_list.h"

#include "hndp/io/decimal.h"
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
    double v = 0;
    if (!ParseDecimal(item, &v))
      throw InputError(what + ": item " + std::to_string(out.size() + 1) + " ('" + item +
                       "') is not a finite number");
    out.push_back(v);
  }
  return out;
}

}  // namespace hndp::io
