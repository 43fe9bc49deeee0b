#include "hndp/io/error.h"

#include <utility>

namespace hndp {
namespace {

std::string Where(const std::string& file, int line, const std::string& field,
                  const std::string& message) {
  std::string s = file;
  if (!file.empty() && line > 0) s += ":" + std::to_string(line);
  if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
  return s.empty() ? message : s + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& message)
    : Error(Where(file, line, field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      line_(line) {}

}  // namespace hndp
