// Bus config JSON. nlohmann/json is header-only, so the runtime-only build
// (no nlohmann_json CMake package) can still parse the file.
#include "hndp/bridge/bus_config.h"

// GCC 12 reports a false -Wrestrict inside std::string operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/io/read_file.h"

namespace hndp::bridge {

namespace {

struct Bad {
  std::string what;
};

template <typename T>
T Number(const nlohmann::json& obj, const char* key, const std::string& where, double lo, double hi,
         T fallback, bool required) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) throw Bad{where + key + ": missing"};
    return fallback;
  }
  if (!it->is_number()) throw Bad{where + key + ": must be a number"};
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << where << key << ": " << v << " is not in " << lo << ".." << hi;
    throw Bad{s.str()};
  }
  if (std::numeric_limits<T>::is_integer && v != std::floor(v))
    throw Bad{where + key + ": must be an integer"};
  return static_cast<T>(v);
}

void CopyName(char* dst, size_t cap, const std::string& s) {
  std::strncpy(dst, s.c_str(), cap - 1);
  dst[cap - 1] = '\0';
}

}  // namespace

bool ParseBusConfig(const std::string& text, const std::string& source, BusConfig* out,
                    std::string* error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Without nlohmann's "[json.exception.parse_error.101] " prefix.
    const std::string what = e.what();
    const size_t cut = what.find("] ");
    *error = source + ": not valid JSON (" +
             (cut == std::string::npos ? what : what.substr(cut + 2)) + ")";
    return false;
  } catch (const nlohmann::json::out_of_range& e) {  // 1e400: nlohmann's 406, not a parse_error
    const std::string what = e.what();
    const size_t cut = what.find("] ");
    *error = source + ": " + (cut == std::string::npos ? what : what.substr(cut + 2));
    return false;
  }
  try {
    if (!j.is_object()) throw Bad{"top level must be an object"};
    BusConfig c;
    if (auto it = j.find("interface"); it != j.end()) {
      if (!it->is_string() || it->get<std::string>().empty() || it->get<std::string>().size() >= 16)
        throw Bad{"interface: must be an interface name of 1..15 characters"};
      CopyName(c.interface, sizeof c.interface, it->get<std::string>());
    }
    c.bitrate = Number<uint32_t>(j, "bitrate", "", 10000, 8000000, c.bitrate, false);
    c.heartbeat_ms = Number<uint16_t>(j, "heartbeat_ms", "", 1, 65535, c.heartbeat_ms, false);
    c.heartbeat_timeout_ms =
        Number<uint16_t>(j, "heartbeat_timeout_ms", "", 1, 65535, c.heartbeat_timeout_ms, false);
    if (c.heartbeat_timeout_ms <= c.heartbeat_ms)
      throw Bad{"heartbeat_timeout_ms: must be larger than heartbeat_ms (" +
                std::to_string(c.heartbeat_ms) + ")"};
    c.sdo_timeout_ms = Number<uint16_t>(j, "sdo_timeout_ms", "", 1, 65535, c.sdo_timeout_ms, false);
    c.boot_timeout_ms =
        Number<uint16_t>(j, "boot_timeout_ms", "", 1, 65535, c.boot_timeout_ms, false);
    c.following_error_rad =
        Number<double>(j, "following_error_rad", "", 1e-6, 10.0, c.following_error_rad, false);
    c.max_missed_tpdo = Number<int>(j, "max_missed_tpdo", "", 0, 100, c.max_missed_tpdo, false);
    c.max_bus_load = Number<double>(j, "max_bus_load", "", 0.01, 100.0, c.max_bus_load, false);
    auto joints = j.find("joints");
    if (joints == j.end() || !joints->is_array()) throw Bad{"joints: missing or not an array"};
    if (joints->empty() || joints->size() > static_cast<size_t>(kMaxNodes))
      throw Bad{"joints: need 1.." + std::to_string(kMaxNodes) + " entries, got " +
                std::to_string(joints->size())};
    c.joints = static_cast<int>(joints->size());
    for (int i = 0; i < c.joints; ++i) {
      const auto& e = (*joints)[static_cast<size_t>(i)];
      const std::string where = "joints[" + std::to_string(i) + "].";
      if (!e.is_object()) throw Bad{"joints[" + std::to_string(i) + "]: must be an object"};
      JointMapping& m = c.joint[i];
      std::string name = "j" + std::to_string(i + 1);
      if (auto it = e.find("name"); it != e.end()) {
        if (!it->is_string() || it->get<std::string>().empty() ||
            it->get<std::string>().size() >= 16)
          throw Bad{where + "name: must be a string of 1..15 characters"};
        name = it->get<std::string>();
      }
      CopyName(m.name, sizeof m.name, name);
      m.node_id = Number<uint8_t>(e, "node_id", where, 1, 127, 0, true);
      m.counts_per_rad = Number<double>(e, "counts_per_rad", where, 1e-3, 1e9, 0, true);
      m.offset_counts =
          Number<int32_t>(e, "offset_counts", where, -2147483648.0, 2147483647.0, 0, false);
      m.direction = Number<int>(e, "direction", where, -1, 1, 1, false);
      if (m.direction == 0) throw Bad{where + "direction: must be 1 or -1"};
      for (int k = 0; k < i; ++k)
        if (std::strcmp(c.joint[k].name, m.name) == 0)
          throw Bad{where + "name: '" + name + "' is already used by joints[" + std::to_string(k) +
                    "]"};
      for (int k = 0; k < i; ++k)
        if (c.joint[k].node_id == m.node_id)
          throw Bad{where + "node_id: " + std::to_string(m.node_id) +
                    " is already used by joints[" + std::to_string(k) + "]"};
    }
    *out = c;
    return true;
  } catch (const Bad& b) {
    *error = source + ": " + b.what;
  } catch (const nlohmann::json::exception& e) {
    *error = source + ": " + e.what();
  }
  return false;
}

bool LoadBusConfig(const std::string& path, BusConfig* out, std::string* error) {
  std::string text;
  *error = hndp::io::TryReadFile(path, hndp::io::kMaxTextFileBytes, &text);
  if (!error->empty()) return false;
  return ParseBusConfig(text, path, out, error);
}

int32_t RadToCounts(const JointMapping& j, double q) {
  const double c = j.offset_counts + j.direction * std::nearbyint(j.counts_per_rad * q);
  if (c >= 2147483647.0) return 2147483647;
  if (c <= -2147483648.0) return -2147483647 - 1;
  return static_cast<int32_t>(c);
}

double CountsToRad(const JointMapping& j, int32_t counts) {
  return j.direction * (static_cast<double>(counts) - j.offset_counts) / j.counts_per_rad;
}

}  // namespace hndp::bridge
