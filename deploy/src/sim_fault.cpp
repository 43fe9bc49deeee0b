#include "hndp/deploy/sim_fault.h"

#include <cstdlib>
#include <sstream>

#include "hndp/io/error.h"

namespace hndp::deploy {

std::vector<SimFault> ParseSimFaults(const std::vector<std::string>& specs,
                                     const bridge::BusConfig& cfg) {
  std::vector<SimFault> out;
  for (const std::string& spec : specs) {
    SimFault f;
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    std::string p;
    while (std::getline(ss, p, ':')) parts.push_back(p);
    const std::string bad = "--sim-fault '" + spec + "': ";
    if (parts.empty()) throw InputError(bad + "expected KIND:NODE:T or busoff:T");
    f.kind = parts[0];
    std::string t;
    if (f.kind == "busoff") {
      if (parts.size() != 2) throw InputError(bad + "expected busoff:T");
      t = parts[1];
    } else if (f.kind == "emcy" || f.kind == "heartbeat" || f.kind == "freeze" ||
               f.kind == "drop") {
      if (parts.size() != 3) throw InputError(bad + "expected " + f.kind + ":NODE:T");
      char* end = nullptr;
      const long node = std::strtol(parts[1].c_str(), &end, 10);
      for (int j = 0; j < cfg.joints; ++j)
        if (end && *end == '\0' && cfg.joint[j].node_id == node) f.joint = j;
      if (f.joint < 0) throw InputError(bad + "node '" + parts[1] + "' is not in the bus config");
      t = parts[2];
    } else {
      throw InputError(bad + "unknown kind '" + f.kind +
                       "' (emcy, heartbeat, freeze, drop, busoff)");
    }
    char* end = nullptr;
    f.at = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !(f.at >= 0))
      throw InputError(bad + "time '" + t + "' is not a number of seconds >= 0");
    out.push_back(f);
  }
  return out;
}

}  // namespace hndp::deploy
