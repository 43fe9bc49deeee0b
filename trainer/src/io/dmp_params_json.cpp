#include "hndp/trainer/dmp_params_json.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/io/read_file.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/json_file.h"

namespace hndp::trainer {
namespace {

using nlohmann::json;

struct Reader {
  const json& j;
  std::string source;

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw FileFormatError(source + ": field '" + field + "' " + what);
  }
  const json& Get(const std::string& f) const {
    const auto it = j.find(f);
    if (it == j.end()) throw FileFormatError(source + ": missing field '" + f + "'");
    return *it;
  }
  double Number(const std::string& f, const json& v) const {
    if (!v.is_number()) Fail(f, "must be a number, found " + std::string(v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(f, "must be finite");
    return x;
  }
  double Positive(const std::string& f) const {
    const double x = Number(f, Get(f));
    if (!(x > 0)) Fail(f, "must be > 0, found " + Get(f).dump());
    return x;
  }
  int Count(const std::string& f, int min) const {
    const json& v = Get(f);
    if (!v.is_number_integer() || v.get<long long>() < min || v.get<long long>() > 100000000) {
      Fail(f, "must be an integer >= " + std::to_string(min) + ", found " + v.dump());
    }
    return v.get<int>();
  }
  std::vector<double> Vector(const std::string& f, int n) const {
    const json& v = Get(f);
    if (!v.is_array() || static_cast<int>(v.size()) != n) {
      Fail(f, "must be an array of " + std::to_string(n) + " numbers (dof), found " +
                  (v.is_array() ? std::to_string(v.size()) + " entries" : v.type_name()));
    }
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(Number(f + "[" + std::to_string(i) + "]", v[i]));
    return out;
  }
};

}  // namespace

const char* ForcingModeName(ForcingMode m) {
  return m == ForcingMode::kUnscaled ? "unscaled" : "scaled";
}

DmpParams ParseDmpParamsJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = ParseJsonText(text, source);  // also refuses duplicate keys and deep nesting
  } catch (const JsonFileError& e) {
    throw FileFormatError(e.what());
  }
  if (!j.is_object()) throw FileFormatError(source + ": expected a JSON object");
  const Reader r{j, source};
  DmpParams p;
  DmpSettings& s = p.settings;
  s.dof = r.Count("dof", 1);
  s.n_basis = r.Count("n_basis", 2);
  const int S = r.Count("substeps", 1);
  s.a_x = r.Positive("a_x");
  s.a_z = r.Positive("a_z");
  s.tau = r.Positive("tau");
  const bool has_T = j.contains("points"), has_l = j.contains("substeps_per_point");
  const int T = has_T ? r.Count("points", 1) : 0, l = has_l ? r.Count("substeps_per_point", 1) : 0;
  if (!has_T && !has_l) {
    s.points = S, s.substeps_per_point = 1;
  } else if (has_T && has_l) {
    if (static_cast<long long>(T) * l != S) {
      r.Fail("substeps", "(" + std::to_string(S) + ") must equal points (" + std::to_string(T) +
                             ") * substeps_per_point (" + std::to_string(l) + ")");
    }
    s.points = T, s.substeps_per_point = l;
  } else if (has_T) {
    if (S % T != 0) {
      r.Fail("points", "(" + std::to_string(T) + ") must divide substeps (" + std::to_string(S) +
                           "): substeps = points * substeps_per_point");
    }
    s.points = T, s.substeps_per_point = S / T;
  } else {
    if (S % l != 0) {
      r.Fail("substeps_per_point",
             "(" + std::to_string(l) + ") must divide substeps (" + std::to_string(S) + ")");
    }
    s.points = S / l, s.substeps_per_point = l;
  }
  if (j.contains("forcing")) {
    const json& f = j["forcing"];
    if (f == "scaled") {
      s.forcing = ForcingMode::kScaled;
    } else if (f == "unscaled") {
      s.forcing = ForcingMode::kUnscaled;
    } else {
      r.Fail("forcing", "must be \"scaled\" or \"unscaled\", found " + f.dump());
    }
  }
  const json& w = r.Get("w");
  if (!w.is_array() || static_cast<int>(w.size()) != s.dof) {
    r.Fail("w", "must be " + std::to_string(s.dof) + " rows (dof) of " + std::to_string(s.n_basis) +
                    " numbers (n_basis), found " +
                    (w.is_array() ? std::to_string(w.size()) + " rows" : w.type_name()));
  }
  for (int d = 0; d < s.dof; ++d) {
    const json& row = w[d];
    if (!row.is_array() || static_cast<int>(row.size()) != s.n_basis) {
      r.Fail("w", "row " + std::to_string(d) + " must have " + std::to_string(s.n_basis) +
                      " numbers (n_basis), found " +
                      (row.is_array() ? std::to_string(row.size()) : row.type_name()));
    }
    for (int i = 0; i < s.n_basis; ++i) {
      p.w.push_back(r.Number("w[" + std::to_string(d) + "][" + std::to_string(i) + "]", row[i]));
    }
  }
  p.goal = r.Vector("goal", s.dof);
  p.y0 = r.Vector("y0", s.dof);
  p.dy0 = r.Vector("dy0", s.dof);
  if (const char* e = DmpSettingsError(s)) throw FileFormatError(source + ": " + e);
  return p;
}

DmpParams ReadDmpParamsJson(const std::string& path) {
  std::string text;
  const std::string why = hndp::io::TryReadFile(path, hndp::io::kMaxTextFileBytes, &text);
  if (!why.empty()) throw FileFormatError(why);
  return ParseDmpParamsJson(text, path);
}

std::string DmpParamsToJson(const DmpParams& p) {
  const DmpSettings& s = p.settings;
  json j;
  j["dof"] = s.dof;
  j["n_basis"] = s.n_basis;
  j["substeps"] = DmpSubsteps(s);
  j["points"] = s.points;
  j["substeps_per_point"] = s.substeps_per_point;
  j["forcing"] = ForcingModeName(s.forcing);
  j["a_x"] = s.a_x;
  j["a_z"] = s.a_z;
  j["tau"] = s.tau;
  json w = json::array();
  for (int d = 0; d < s.dof; ++d) {
    w.push_back(
        std::vector<double>(p.w.begin() + d * s.n_basis, p.w.begin() + (d + 1) * s.n_basis));
  }
  j["w"] = w;
  j["goal"] = p.goal;
  j["y0"] = p.y0;
  j["dy0"] = p.dy0;
  // One field per line; arrays stay on one line each for readability.
  std::string out = "{\n";
  const char* order[] = {"dof",     "n_basis", "substeps", "points", "substeps_per_point",
                         "forcing", "a_x",     "a_z",      "tau",    "goal",
                         "y0",      "dy0"};
  for (const char* k : order) out += "  \"" + std::string(k) + "\": " + j[k].dump() + ",\n";
  out += "  \"w\": [\n";
  for (int d = 0; d < s.dof; ++d) {
    out += "    " + w[d].dump() + (d + 1 < s.dof ? ",\n" : "\n");
  }
  out += "  ]\n}\n";
  return out;
}

void WriteDmpParamsJson(const std::string& path, const DmpParams& p) {
  WriteFileAtomically(path, DmpParamsToJson(p));
}

}  // namespace hndp::trainer
