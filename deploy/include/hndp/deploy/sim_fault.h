// Faults injected into simulated drives while streaming (`hndp stream
// --sim-fault`), to see the bridge's reaction without hardware.
#pragma once

#include <string>
#include <vector>

#include "hndp/bridge/bus_config.h"

namespace hndp::deploy {

// --sim-fault KIND:NODE:T — inject into the simulated drive NODE at T seconds
// after streaming starts. KIND: emcy (EMCY 0x2310, drive goes to Fault),
// heartbeat (stops its heartbeat), freeze (position stalls), drop (deaf and
// mute); busoff:T takes the master's controller off the bus for 50 ms.
struct SimFault {
  std::string kind;
  int joint = -1;
  double at = 0;
  bool done = false;
};

// Parses "--sim-fault" values; NODE must be a node of `cfg`. Throws
// hndp::InputError "--sim-fault 'SPEC': <reason>".
std::vector<SimFault> ParseSimFaults(const std::vector<std::string>& specs,
                                     const bridge::BusConfig& cfg);

}  // namespace hndp::deploy
