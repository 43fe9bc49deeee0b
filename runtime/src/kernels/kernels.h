// Compute kernels of the policy network (internal to hndp_runtime).
//
// Every kernel works on caller-provided memory only: no allocation, no
// exceptions, no locks, no I/O. The model loader plans one arena and sizes
// each region with the *Floats() queries below; Policy::infer then calls the
// kernels of the KernelSet picked once at load for this CPU.
//
// Layouts (docs/KERNELS.md, network semantics in helpers/NETWORK.md):
//   activations  HWC (channels last), float32, row-major, tightly packed
//   conv weights OHWI = [out_c][kh][kw][in_c] in the model file; the fast path
//                consumes the packed form made at load by PackConvWeights()
//   dense        weights [out][in] row-major, bias [out]
//
// Two families:
//   ref::*       plain loops over the natural layouts: the oracle the fast
//                kernels are tested against (and the documentation of what
//                each layer computes).
//   KernelSet    the dispatched kernels (packed conv weights), chosen with
//                SelectKernels(DetectIsa()) at load.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hndp::kernels {

// Memory handed to the kernels should be aligned to this (the fast paths use
// unaligned loads, so it is a speed hint, not a requirement).
inline constexpr size_t kArenaAlignment = 64;

// Output channels are processed in blocks of this many lanes (one AVX-512
// register); the packed conv weights are laid out in such blocks.
inline constexpr int kConvBlock = 16;

struct ConvShape {
  int in_h = 0, in_w = 0, in_c = 0;
  int out_c = 0;
  int kernel_h = 0, kernel_w = 0;
  int stride = 1;
  int pad = 0;  // zero padding on all four sides

  constexpr int out_h() const { return (in_h + 2 * pad - kernel_h) / stride + 1; }
  constexpr int out_w() const { return (in_w + 2 * pad - kernel_w) / stride + 1; }
  // All sizes positive, kernel fits the padded input, pad < kernel.
  constexpr bool valid() const {
    return in_h > 0 && in_w > 0 && in_c > 0 && out_c > 0 && kernel_h > 0 && kernel_w > 0 &&
           stride > 0 && pad >= 0 && pad < kernel_h && pad < kernel_w &&
           in_h + 2 * pad >= kernel_h && in_w + 2 * pad >= kernel_w;
  }
  size_t input_floats() const { return size_t(in_h) * in_w * in_c; }
  size_t output_floats() const { return size_t(out_h()) * out_w() * out_c; }
  size_t weight_floats() const { return size_t(out_c) * kernel_h * kernel_w * in_c; }
  // Multiply-accumulates of one forward pass (FLOP = 2 * macs).
  double macs() const { return double(output_floats()) * kernel_h * kernel_w * in_c; }
};

// ---- Conv weight packing (done once, at load) --------------------------------
// Packed layout: [ceil(out_c/16)][kh][kw][in_c][16], output channels beyond
// out_c zero-filled; 5x5 stride-1 layers instead hold their Winograd
// transform, [36][ceil(out_c/16)][round16(in_c)][16] (winograd.h). The same
// for every ISA, so packing does not depend on the dispatch decision.
size_t PackedConvWeightsFloats(const ConvShape& s) noexcept;
void PackConvWeights(const ConvShape& s, const float* ohwi, float* packed) noexcept;

// Scratch the dispatched conv needs for this shape (floats): a zero-bordered
// copy of the input when pad > 0, plus the Winograd tile buffers for 5x5
// stride-1 layers (~150 KB for the default net). Largest over all ISAs.
size_t ConvScratchFloats(const ConvShape& s) noexcept;

// Floating-point operations the dispatched conv executes for this shape
// (an FMA counts 2, padded lanes of a partial 16-channel block count): direct
// layers 2 * macs() over whole blocks; Winograd layers their 36 GEMMs plus
// the input and output transforms. Read against 2 * macs() (the direct
// convolution's count) to see what Winograd saves; benchmarks divide by it
// to report the fraction of the FMA peak actually used.
double ConvExecutedFlops(const ConvShape& s) noexcept;

// ---- Image input ---------------------------------------------------------------
// An 8-bit camera image, gray (channels 1) or RGB (channels 3), rows
// `row_bytes` apart (>= width * channels).
struct ImageU8 {
  const uint8_t* data = nullptr;
  int width = 0, height = 0, channels = 0;
  size_t row_bytes = 0;
};

// ---- Reference kernels (the oracle) ----------------------------------------------
namespace ref {

// out[oh][ow][o] = bias[o] + sum_{kh,kw,i} in[oh*s+kh-pad][ow*s+kw-pad][i] * w[o][kh][kw][i]
// (zero outside the input), then max(0, .) if relu. bias may be null (zero).
void Conv2d(const ConvShape& s, const float* in, const float* ohwi, const float* bias, bool relu,
            float* out) noexcept;

// y[o] = b[o] + sum_i w[o][i] x[i]; ReLU if relu. b may be null.
void Dense(int in_n, int out_n, const float* x, const float* w, const float* b, bool relu,
           float* y) noexcept;

// Per channel c of the HxWxC input: softmax over all (h, w) of in/temperature,
// out[c] = E[X(w)], out[C + c] = E[Y(h)] with X(w) = -1 + 2w/(W-1),
// Y(h) = -1 + 2h/(H-1) (0 when W or H is 1). out has 2C floats.
void SpatialSoftmax(int h, int w, int c, float temperature, const float* in, float* out) noexcept;

// Bilinear resize with half-pixel centres (cv::resize INTER_LINEAR geometry,
// computed in float without the 8-bit rounding of cv::resize on CV_8U) of src
// to dst_w x dst_h, then per channel out = (p/255 - mean[c]) / std_dev[c].
// dst is HWC float with src.channels channels.
void ResizeNormalize(const ImageU8& src, int dst_w, int dst_h, const float* mean,
                     const float* std_dev, float* dst) noexcept;

// x = max(0, x) in place.
void Relu(float* x, size_t n) noexcept;

// x = tanh(x) in place. The only tanh: the dispatched path uses it too (the RL
// policies' hidden layers are ~200 values, not worth a vector version).
void Tanh(float* x, size_t n) noexcept;

}  // namespace ref

// ---- Dispatched kernels ------------------------------------------------------------
enum class Isa : uint8_t {
  kPortable,  // plain C++ (GCC vector extensions; NEON on aarch64)
  kAvx2,      // x86-64 AVX2 + FMA
  kAvx512,    // x86-64 AVX-512F
};
const char* IsaName(Isa isa) noexcept;

// Best ISA that is both compiled in and supported by this CPU.
Isa DetectIsa() noexcept;

struct KernelSet {
  Isa isa;
  // As ref::Conv2d but with weights packed by PackConvWeights() and `scratch`
  // of ConvScratchFloats(s) floats (may be null when that is 0). in, out,
  // scratch must not overlap.
  void (*conv2d)(const ConvShape& s, const float* in, const float* packed_w, const float* bias,
                 bool relu, float* scratch, float* out) noexcept;
  // As ref::Dense (x and y must not overlap).
  void (*dense)(int in_n, int out_n, const float* x, const float* w, const float* b, bool relu,
                float* y) noexcept;
  // As ref::SpatialSoftmax.
  void (*spatial_softmax)(int h, int w, int c, float temperature, const float* in,
                          float* out) noexcept;
  // As ref::ResizeNormalize.
  void (*resize_normalize)(const ImageU8& src, int dst_w, int dst_h, const float* mean,
                           const float* std_dev, float* dst) noexcept;
  // As ref::Relu.
  void (*relu)(float* x, size_t n) noexcept;
};

// The kernels for `isa`; an ISA not compiled in or not supported by this CPU
// falls back to the best one that is (check the returned .isa).
const KernelSet& SelectKernels(Isa isa) noexcept;
inline const KernelSet& BestKernels() noexcept { return SelectKernels(DetectIsa()); }

}  // namespace hndp::kernels
