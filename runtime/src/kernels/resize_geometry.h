// Source taps of bilinear resize with half-pixel centres, computed exactly as
// cv::resize(INTER_LINEAR) does (double scale, float source coordinate,
// clamped at both borders), so that our geometry equals OpenCV's.
#pragma once

namespace hndp::kernels::detail {
// Internal linkage on purpose: this header is also compiled into the
// ISA-specific translation units (-mavx512f ...), and an inline function with
// external linkage could end up shared with code that must run on any CPU.
namespace {

struct Tap {
  int i0, i1;  // source indices (clamped)
  float f;     // weight of i1; i0 gets 1 - f
};

inline Tap ResizeTap(int d, int src_n, int dst_n) {
  const double scale = double(src_n) / double(dst_n);
  float pos = float((d + 0.5) * scale - 0.5);
  // __builtin_floorf, not std::floor: an inline std function compiled into
  // the -mavx512f unit could be the copy the linker keeps for everyone.
  int i = int(__builtin_floorf(pos));
  float f = pos - float(i);
  if (i < 0) i = 0, f = 0.0f;
  if (i >= src_n - 1) i = src_n - 1, f = 0.0f;
  return Tap{i, i + 1 < src_n ? i + 1 : i, f};
}

}  // namespace
}  // namespace hndp::kernels::detail
