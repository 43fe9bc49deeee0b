// Text files people edit in a spreadsheet (demo CSVs, round labels): its
// "CSV UTF-8" export starts with a UTF-8 byte order mark, which would
// otherwise become part of the first header name.
#pragma once

#include <string>

namespace hndp::trainer {

inline std::string WithoutByteOrderMark(const std::string& text) {
  return text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text;
}

}  // namespace hndp::trainer
