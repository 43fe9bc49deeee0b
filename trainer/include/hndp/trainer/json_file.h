// Reading a JSON file a user hands us (dataset.json, training configs,
// recordings' sidecars): one error line naming the file and line:column,
// a folder or an oversized file refused before reading, a key given twice
// in one object refused (nlohmann would keep the last silently), and so is
// nesting deeper than kMaxJsonDepth.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "hndp/io/error.h"

namespace hndp::trainer {

struct JsonFileError : hndp::InputError {
  using hndp::InputError::InputError;
};

inline constexpr long long kMaxJsonFileBytes = 256LL << 20;
inline constexpr int kMaxJsonDepth = 64;  // arrays/objects inside each other

// Throws JsonFileError: "p: cannot open", "p: is a folder, expected a JSON
// file", "p:3:13: invalid JSON", "p: key 'epochs' given twice in one object",
// "p: arrays and objects nested more than 64 deep".
nlohmann::json ReadJsonFile(const std::string& path);

// The same checks on text already read; `name` prefixes the messages.
nlohmann::json ParseJsonText(const std::string& text, const std::string& name);

}  // namespace hndp::trainer
