// Cycle timing of the deadline loop: how late each wake-up was relative to
// its absolute deadline. Storage is reserved up front; Add() never allocates.
#pragma once

#include <cstdint>
#include <vector>

namespace hndp::bridge {

struct JitterSummary {
  int64_t count = 0;
  double min_us = 0, median_us = 0, p99_us = 0, max_us = 0;
  int64_t overruns = 0;  // wake-ups later than one full period
};

class JitterStats {
 public:
  void Reserve(int64_t cycles, int64_t period_ns);
  void Add(int64_t lateness_ns);
  JitterSummary Summarize() const;  // sorts a copy: call after the loop

 private:
  std::vector<int64_t> samples_;
  int64_t period_ns_ = 0;
  int64_t overruns_ = 0;
};

}  // namespace hndp::bridge
