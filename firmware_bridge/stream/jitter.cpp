#include "hndp/bridge/jitter.h"

#include <algorithm>

namespace hndp::bridge {

void JitterStats::Reserve(int64_t cycles, int64_t period_ns) {
  samples_.clear();
  samples_.reserve(static_cast<size_t>(cycles));
  period_ns_ = period_ns;
  overruns_ = 0;
}

void JitterStats::Add(int64_t lateness_ns) {
  if (period_ns_ > 0 && lateness_ns > period_ns_) ++overruns_;
  if (samples_.size() < samples_.capacity()) samples_.push_back(lateness_ns);  // never reallocates
}

JitterSummary JitterStats::Summarize() const {
  JitterSummary s;
  s.overruns = overruns_;
  if (samples_.empty()) return s;
  std::vector<int64_t> v = samples_;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const size_t i =
        std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    return static_cast<double>(v[i]) / 1000.0;
  };
  s.count = static_cast<int64_t>(v.size());
  s.min_us = static_cast<double>(v.front()) / 1000.0;
  s.median_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = static_cast<double>(v.back()) / 1000.0;
  return s;
}

}  // namespace hndp::bridge
