// Reading a JSON file a user hands us (dataset.json, training configs,
// recordings' sidecars): one error line naming the file and line:column,
// a folder or an oversized file refused before reading, and a key given
// twice in one object refused (nlohmann would keep the last silently).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace hndp::trainer {

struct JsonFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr long long kMaxJsonFileBytes = 256LL << 20;

// Throws JsonFileError: "p: cannot open", "p: is a folder, expected a JSON
// file", "p:3:13: invalid JSON", "p:4:3: key 'epochs' given twice".
nlohmann::json ReadJsonFile(const std::string& path);

// The same checks on text already read; `name` prefixes the messages.
nlohmann::json ParseJsonText(const std::string& text, const std::string& name);

}  // namespace hndp::trainer
