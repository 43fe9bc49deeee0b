// The last line before a target reaches a drive: every position sent is
// inside the joint limits and every step between consecutive targets is
// within the velocity limit, checked in drive counts (after rounding), so no
// frame on the bus can ever carry a target outside the limits.
#pragma once

#include <cstdint>

#include "hndp/bridge/bus_config.h"
#include "hndp/robot.h"

namespace hndp::bridge {

class TargetGuard {
 public:
  // Limits in SI units; `period` = time between targets [s].
  void Configure(const JointMapping& mapping, const JointLimits& limits, double period);
  // Starts from the measured position (counts); false if it is outside the limits.
  bool Reset(int32_t measured_counts);
  // Converts `q` [rad] to counts and clamps it into the limits and the
  // velocity step. A non-finite q holds the previous target. Returns the
  // counts to send; *clamped tells whether the request was altered.
  int32_t Next(double q, bool* clamped);
  int32_t last() const { return last_; }
  int32_t min_counts() const { return lo_; }
  int32_t max_counts() const { return hi_; }
  int32_t max_step() const { return step_; }

 private:
  JointMapping map_{};
  int32_t lo_ = 0, hi_ = 0;  // position bounds in counts (inside the limits after rounding)
  int32_t step_ = 0;         // max |counts| change per period
  int32_t last_ = 0;
};

}  // namespace hndp::bridge
