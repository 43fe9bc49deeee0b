// The CAN bus as wired: which node drives which joint, and how radians map
// to drive counts. Loaded from JSON (firmware_bridge/config/panda_bus.json is
// the shipped Panda layout, nodes 1..7):
//
//   { "interface": "can0", "bitrate": 1000000,
//     "heartbeat_ms": 100, "heartbeat_timeout_ms": 250,
//     "sdo_timeout_ms": 100, "boot_timeout_ms": 2000,
//     "following_error_rad": 0.05, "max_missed_tpdo": 0, "max_bus_load": 0.70,
//     "joints": [ { "name": "j1", "node_id": 1, "counts_per_rad": 83443.03,
//                   "offset_counts": 0, "direction": 1 }, ... ] }
//
// counts = offset_counts + direction * round(counts_per_rad * q[rad]).
#pragma once

#include <cstdint>
#include <string>

#include "hndp/robot.h"

namespace hndp::bridge {

inline constexpr int kMaxNodes = kMaxJoints;

struct JointMapping {
  char name[16] = {};
  uint8_t node_id = 0;        // 1..127
  double counts_per_rad = 0;  // > 0
  int32_t offset_counts = 0;  // drive counts at q = 0
  int direction = 1;          // +1 or -1
};

struct BusConfig {
  char interface[16] = "can0";
  uint32_t bitrate = 1000000;           // [bit/s] nominal (arbitration) rate
  uint16_t heartbeat_ms = 100;          // producer time written to 0x1017
  uint16_t heartbeat_timeout_ms = 250;  // consumer: a node silent this long is lost
  uint16_t sdo_timeout_ms = 100;
  uint16_t boot_timeout_ms = 2000;
  double following_error_rad = 0.05;  // |target - actual| allowed per joint
  int max_missed_tpdo = 0;            // consecutive cycles without feedback tolerated
  double max_bus_load = 0.70;         // refuse configurations above this
  int joints = 0;
  JointMapping joint[kMaxNodes];
};

// Parses JSON text; on error returns false and sets `error` to one line
// naming `source`, the field and the problem ("bus.json: joints[2].node_id: 0 is not in 1..127").
bool ParseBusConfig(const std::string& json, const std::string& source, BusConfig* out,
                    std::string* error);
bool LoadBusConfig(const std::string& path, BusConfig* out, std::string* error);

// Unit conversion, rounding to the nearest count.
int32_t RadToCounts(const JointMapping& j, double q);
double CountsToRad(const JointMapping& j, int32_t counts);

}  // namespace hndp::bridge
