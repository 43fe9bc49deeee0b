// The one-line error both command-line tools print when a model file cannot
// be loaded or used.
#pragma once

#include <string>

namespace hndp::deploy {

// "path: CODE: message", naming the file once: Model::Load's messages
// already start with "path: ". `code` null: no code (Policy::Create).
std::string ModelFileError(const std::string& path, const char* code, const std::string& message);

}  // namespace hndp::deploy
