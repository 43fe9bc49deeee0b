// CAN bus load estimate with worst-case bit stuffing (Davis, Burns, Bril,
// Lukkien 2007: C = 8n + g + 13 + floor((g + 8n - 1)/4) bits, g = 34 for
// 11-bit, 54 for 29-bit identifiers; includes the 3-bit intermission).
#pragma once

#include <cstdint>

#include "hndp/bridge/bus_config.h"

namespace hndp::bridge {

// Worst-case bits on the wire for one classic data frame of `bytes` payload.
int WorstCaseFrameBits(int bytes, bool extended = false);

struct BusLoad {
  double bits_per_cycle = 0;   // cyclic traffic: RPDOs + SYNC + TPDOs
  double bits_per_second = 0;  // cyclic + heartbeats
  double load = 0;             // bits_per_second / bitrate
};

// Cyclic traffic of the CSP master: per cycle N RPDOs (6 bytes: target +
// controlword), one SYNC (0 bytes), N TPDOs (6 bytes); plus N heartbeats
// (1 byte) per heartbeat period.
BusLoad EstimateBusLoad(const BusConfig& config, double rate_hz);

}  // namespace hndp::bridge
