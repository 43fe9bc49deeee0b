#include "hndp/trainer/json_file.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "hndp/io/read_file.h"

namespace hndp::trainer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string LineColumn(const std::string& s, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i + 1 < byte && i < s.size(); ++i) {
    if (s[i] == '\n')
      ++line, col = 1;
    else
      ++col;
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

struct DuplicateKey {
  std::string key;
};
struct TooDeep {};

}  // namespace

json ParseJsonText(const std::string& text, const std::string& name) {
  // One set of keys per open object; the callback sees every key as parsed.
  // `depth` is the nesting ceiling: nlohmann's dump() (our error messages
  // quote the value found) recurses once per level, so 10^5 nested arrays
  // overflowed the stack.
  std::vector<std::set<std::string>> open;
  const json::parser_callback_t cb = [&open](int depth, json::parse_event_t event, json& parsed) {
    if (depth > kMaxJsonDepth) throw TooDeep{};
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() &&
        !open.back().insert(parsed.get<std::string>()).second)
      throw DuplicateKey{parsed.get<std::string>()};
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const json::parse_error& e) {
    throw JsonFileError(name + ":" + LineColumn(text, e.byte) + ": invalid JSON");
  } catch (const json::out_of_range& e) {
    // A number past double's range (1e400): nlohmann's 406, not a parse_error.
    const std::string what = e.what();
    const size_t cut = what.find("] ");  // drop "[json.exception.out_of_range.406] "
    throw JsonFileError(name + ": " + (cut == std::string::npos ? what : what.substr(cut + 2)));
  } catch (const DuplicateKey& d) {
    throw JsonFileError(name + ": key '" + d.key + "' given twice in one object");
  } catch (const TooDeep&) {
    throw JsonFileError(name + ": arrays and objects nested more than " +
                        std::to_string(kMaxJsonDepth) + " deep");
  }
}

json ReadJsonFile(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw JsonFileError(path + ": is a folder, expected a JSON file");
  std::string text;
  const std::string why = hndp::io::TryReadFile(path, kMaxJsonFileBytes, &text);
  if (!why.empty()) throw JsonFileError(why);
  return ParseJsonText(text, path);
}

}  // namespace hndp::trainer
