#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/io/read_file.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/json_file.h"

namespace hndp::trainer {

GoalBounds ReadGoalBoundsJson(const std::string& path, int dof) {
  std::string text;
  const std::string why = hndp::io::TryReadFile(path, hndp::io::kMaxTextFileBytes, &text);
  if (!why.empty()) throw FileFormatError(why);
  nlohmann::json j;
  try {
    j = ParseJsonText(text, path);
  } catch (const JsonFileError& e) {
    throw FileFormatError(e.what());
  }
  if (!j.is_object()) throw FileFormatError(path + ": expected a JSON object with q_min, q_max");
  GoalBounds b;
  for (const char* f : {"q_min", "q_max"}) {
    if (!j.contains(f)) throw FileFormatError(path + ": missing field '" + f + "'");
    const auto& v = j[f];
    if (!v.is_array() || static_cast<int>(v.size()) != dof) {
      throw FileFormatError(path + ": field '" + f + "' must be an array of " +
                            std::to_string(dof) + " numbers (one per joint of the demo), found " +
                            (v.is_array() ? std::to_string(v.size()) + " entries" : v.type_name()));
    }
    std::vector<double>& out = std::string(f) == "q_min" ? b.q_min : b.q_max;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        throw FileFormatError(path + ": field '" + f + "[" + std::to_string(i) +
                              "]' must be a finite number");
      }
      out.push_back(v[i].get<double>());
    }
  }
  for (int d = 0; d < dof; ++d) {
    if (!(b.q_min[d] < b.q_max[d])) {
      throw FileFormatError(path + ": joint " + std::to_string(d) + ": q_min (" +
                            std::to_string(b.q_min[d]) + ") must be < q_max (" +
                            std::to_string(b.q_max[d]) + ")");
    }
  }
  return b;
}

}  // namespace hndp::trainer
