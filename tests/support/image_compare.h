// Image comparisons for tests that check two renderings differ (or not).
#pragma once

#include <opencv2/core.hpp>

namespace hndp::test {

// Mean absolute pixel difference (first channel), in grey levels.
inline double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

}  // namespace hndp::test
