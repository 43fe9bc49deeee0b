#include "hndp/deploy/model_message.h"

namespace hndp::deploy {

std::string ModelFileError(const std::string& path, const char* code, const std::string& message) {
  const std::string prefix = path + ": ";
  const std::string rest =
      message.compare(0, prefix.size(), prefix) == 0 ? message.substr(prefix.size()) : message;
  return prefix + (code ? std::string(code) + ": " : std::string()) + rest;
}

}  // namespace hndp::deploy
