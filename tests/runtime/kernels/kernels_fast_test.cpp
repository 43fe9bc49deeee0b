// Every fast kernel set compiled in and supported here against the reference,
// on random shapes (odd sizes, stride 2, padding, channel counts that are not
// multiples of 16), plus the proof that the kernels never allocate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "kernels/kernels.h"

namespace hk = hndp::kernels;

namespace {

constexpr double kTol = 1e-5;  // relative to the magnitude of the sum

std::vector<hk::Isa> AvailableIsas() {
  std::vector<hk::Isa> out;
  for (hk::Isa isa : {hk::Isa::kPortable, hk::Isa::kAvx2, hk::Isa::kAvx512})
    if (hk::SelectKernels(isa).isa == isa) out.push_back(isa);
  return out;
}

std::vector<float> Random(size_t n, std::mt19937& rng, float lo = -1.0f, float hi = 1.0f) {
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

std::vector<float> Abs(std::vector<float> v) {
  for (float& x : v) x = std::fabs(x);
  return v;
}

class FastKernels : public ::testing::TestWithParam<hk::Isa> {
 protected:
  const hk::KernelSet& k() const { return hk::SelectKernels(GetParam()); }
};

// Runs the dispatched conv and the reference; checks |fast - ref| <=
// kTol * (sum |w x| + |b|), the scale of float rounding in the accumulation.
void CheckConv(const hk::KernelSet& k, const hk::ConvShape& s, bool relu, std::mt19937& rng) {
  ASSERT_TRUE(s.valid());
  const auto in = Random(s.input_floats(), rng);
  const auto w = Random(s.weight_floats(), rng, -0.5f, 0.5f);
  const auto bias = Random(size_t(s.out_c), rng);
  std::vector<float> packed(hk::PackedConvWeightsFloats(s));
  hk::PackConvWeights(s, w.data(), packed.data());
  std::vector<float> scratch(hk::ConvScratchFloats(s));
  // Guard floats after the output catch writes past out_c or the last pixel.
  std::vector<float> fast(s.output_floats() + 16, 12345.0f), ref(s.output_floats()),
      mag(s.output_floats());
  k.conv2d(s, in.data(), packed.data(), bias.data(), relu, scratch.data(), fast.data());
  hk::ref::Conv2d(s, in.data(), w.data(), bias.data(), relu, ref.data());
  const auto ain = Abs(in), aw = Abs(w), ab = Abs(bias);
  hk::ref::Conv2d(s, ain.data(), aw.data(), ab.data(), false, mag.data());
  size_t bad = 0;
  for (size_t i = 0; i < ref.size() && bad < 5; ++i) {
    if (std::fabs(double(fast[i]) - ref[i]) > kTol * mag[i] + 1e-30) {
      ++bad;
      ADD_FAILURE() << "conv " << s.in_h << "x" << s.in_w << "x" << s.in_c << " -> " << s.out_c
                    << " k" << s.kernel_h << "x" << s.kernel_w << " s" << s.stride << " p" << s.pad
                    << " at " << i << ": fast " << fast[i] << " ref " << ref[i];
    }
  }
  for (size_t i = s.output_floats(); i < fast.size(); ++i) ASSERT_EQ(fast[i], 12345.0f);
}

TEST_P(FastKernels, ConvMatchesReferenceOnRandomShapes) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> u(0, 1 << 30);
  for (int trial = 0; trial < 40; ++trial) {
    hk::ConvShape s;
    s.kernel_h = 1 + u(rng) % 7;
    s.kernel_w = 1 + u(rng) % 7;
    s.stride = 1 + u(rng) % 2;
    s.pad = u(rng) % std::min(s.kernel_h, s.kernel_w);
    s.in_h = std::max(1, s.kernel_h - 2 * s.pad) + u(rng) % 20;
    s.in_w = std::max(1, s.kernel_w - 2 * s.pad) + u(rng) % 40;
    const int cs[] = {1, 3, 5, 16, 17, 32, 64};
    s.in_c = cs[u(rng) % 7];
    const int os[] = {1, 7, 16, 20, 32, 33, 48, 64};
    s.out_c = os[u(rng) % 8];
    CheckConv(k(), s, trial % 2 == 0, rng);
  }
}

TEST_P(FastKernels, ConvMatchesReferenceOnTheDefaultNetworkLayers) {
  std::mt19937 rng(7);
  // The three layers of the default net with their real channels and kernels,
  // on smaller images (the full 224x224 reference is slow under sanitizers);
  // widths give both full register tiles and remainders.
  CheckConv(k(), hk::ConvShape{41, 45, 3, 64, 7, 7, 2, 0}, true, rng);
  CheckConv(k(), hk::ConvShape{20, 40, 64, 32, 5, 5, 1, 0}, true, rng);
  CheckConv(k(), hk::ConvShape{19, 33, 32, 32, 5, 5, 1, 0}, true, rng);
}

// 5x5 stride 1 runs as Winograd F(2x2, 5x5): odd and even output sizes (the
// last tile half outside), 1x1 outputs, padding, channel counts off 16.
TEST_P(FastKernels, WinogradConvMatchesReference) {
  std::mt19937 rng(9);
  for (const hk::ConvShape& s :
       {hk::ConvShape{5, 5, 1, 1, 5, 5, 1, 0}, hk::ConvShape{6, 6, 3, 16, 5, 5, 1, 0},
        hk::ConvShape{9, 12, 17, 20, 5, 5, 1, 0}, hk::ConvShape{8, 31, 64, 32, 5, 5, 1, 2},
        hk::ConvShape{11, 70, 32, 33, 5, 5, 1, 1}, hk::ConvShape{30, 5, 5, 7, 5, 5, 1, 0},
        hk::ConvShape{3, 3, 8, 48, 5, 5, 1, 2}}) {
    CheckConv(k(), s, true, rng);
    CheckConv(k(), s, false, rng);
  }
}

TEST_P(FastKernels, DenseMatchesReference) {
  std::mt19937 rng(3);
  for (auto [in_n, out_n] : {std::pair{74, 40}, {40, 40}, {40, 77}, {1, 1}, {16, 3}, {33, 5}}) {
    const auto x = Random(in_n, rng), w = Random(size_t(in_n) * out_n, rng), b = Random(out_n, rng);
    std::vector<float> fast(out_n), ref(out_n), mag(out_n);
    for (bool relu : {false, true}) {
      k().dense(in_n, out_n, x.data(), w.data(), b.data(), relu, fast.data());
      hk::ref::Dense(in_n, out_n, x.data(), w.data(), b.data(), relu, ref.data());
      const auto ax = Abs(x), aw = Abs(w), ab = Abs(b);
      hk::ref::Dense(in_n, out_n, ax.data(), aw.data(), ab.data(), false, mag.data());
      for (int o = 0; o < out_n; ++o) EXPECT_NEAR(fast[o], ref[o], kTol * mag[o]) << o;
    }
  }
  // Null bias means zero.
  const float x[2] = {1, 2}, w[2] = {3, 4};
  float y;
  k().dense(2, 1, x, w, nullptr, false, &y);
  EXPECT_FLOAT_EQ(y, 11.0f);
}

TEST_P(FastKernels, SpatialSoftmaxMatchesReference) {
  std::mt19937 rng(5);
  struct Case {
    int h, w, c;
    float t, amp;
  };
  for (const Case& cs :
       {Case{101, 101, 32, 1.0f, 3.0f}, Case{7, 5, 3, 0.3f, 10.0f}, Case{1, 9, 17, 2.0f, 1.0f},
        Case{9, 1, 16, 1.0f, 50.0f}, Case{13, 11, 40, 0.05f, 2.0f}}) {
    const auto a = Random(size_t(cs.h) * cs.w * cs.c, rng, -cs.amp, cs.amp);
    std::vector<float> fast(2 * cs.c), ref(2 * cs.c);
    k().spatial_softmax(cs.h, cs.w, cs.c, cs.t, a.data(), fast.data());
    hk::ref::SpatialSoftmax(cs.h, cs.w, cs.c, cs.t, a.data(), ref.data());
    // Expectations lie in [-1, 1]: compare on that scale.
    for (int i = 0; i < 2 * cs.c; ++i)
      EXPECT_NEAR(fast[i], ref[i], kTol) << cs.h << "x" << cs.w << "x" << cs.c << " " << i;
  }
}

TEST_P(FastKernels, ResizeNormalizeMatchesReference) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> px(0, 255);
  struct Case {
    int sw, sh, c, dw, dh;
  };
  for (const Case& cs : {Case{640, 480, 3, 224, 224}, Case{100, 100, 1, 100, 100},
                         Case{31, 17, 3, 64, 40}, Case{1, 1, 1, 5, 3}, Case{200, 3, 1, 7, 9}}) {
    const size_t row = size_t(cs.sw) * cs.c + 5;  // padded rows
    std::vector<uint8_t> img(row * cs.sh);
    for (auto& p : img) p = uint8_t(px(rng));
    const hk::ImageU8 view{img.data(), cs.sw, cs.sh, cs.c, row};
    const float mean[3] = {0.485f, 0.456f, 0.406f}, sd[3] = {0.229f, 0.224f, 0.225f};
    const size_t n = size_t(cs.dw) * cs.dh * cs.c;
    std::vector<float> fast(n), ref(n);
    k().resize_normalize(view, cs.dw, cs.dh, mean, sd, fast.data());
    hk::ref::ResizeNormalize(view, cs.dw, cs.dh, mean, sd, ref.data());
    for (size_t i = 0; i < n; ++i)
      ASSERT_NEAR(fast[i], ref[i], kTol * std::max(1.0f, std::fabs(ref[i]))) << i;
  }
}

TEST_P(FastKernels, ReluMatchesReference) {
  std::mt19937 rng(13);
  auto a = Random(37, rng), b = a;
  k().relu(a.data(), a.size());
  hk::ref::Relu(b.data(), b.size());
  EXPECT_EQ(a, b);
}

// The whole default network chain, as Policy::infer runs it, allocates nothing.
TEST_P(FastKernels, DefaultNetworkChainAllocatesNothing) {
  std::mt19937 rng(17);
  const hk::ConvShape c1{224, 224, 3, 64, 7, 7, 2, 0}, c2{109, 109, 64, 32, 5, 5, 1, 0},
      c3{105, 105, 32, 32, 5, 5, 1, 1};  // pad 1 here to exercise the scratch path
  std::vector<float> w1(hk::PackedConvWeightsFloats(c1)), w2(hk::PackedConvWeightsFloats(c2)),
      w3(hk::PackedConvWeightsFloats(c3)), b(64, 0.1f),
      scratch(std::max(
          {hk::ConvScratchFloats(c1), hk::ConvScratchFloats(c2), hk::ConvScratchFloats(c3)}));
  const auto raw1 = Random(c1.weight_floats(), rng), raw2 = Random(c2.weight_floats(), rng),
             raw3 = Random(c3.weight_floats(), rng);
  hk::PackConvWeights(c1, raw1.data(), w1.data());
  hk::PackConvWeights(c2, raw2.data(), w2.data());
  hk::PackConvWeights(c3, raw3.data(), w3.data());
  std::vector<uint8_t> img(320 * 240 * 3, 128);
  std::vector<float> x0(c1.input_floats()), x1(c1.output_floats()), x2(c2.output_floats()),
      x3(c3.output_floats()), feat(64), d(40), dw(40 * 64, 0.01f);
  const float mean[3] = {0.5f, 0.5f, 0.5f}, sd[3] = {0.25f, 0.25f, 0.25f};
  const hk::KernelSet& ks = k();
  hndp::test::AllocationScope scope;
  ks.resize_normalize({img.data(), 320, 240, 3, 320 * 3}, 224, 224, mean, sd, x0.data());
  ks.conv2d(c1, x0.data(), w1.data(), b.data(), true, scratch.data(), x1.data());
  ks.conv2d(c2, x1.data(), w2.data(), b.data(), false, scratch.data(), x2.data());
  ks.relu(x2.data(), x2.size());
  ks.conv2d(c3, x2.data(), w3.data(), b.data(), true, scratch.data(), x3.data());
  ks.spatial_softmax(c3.out_h(), c3.out_w(), 32, 1.0f, x3.data(), feat.data());
  ks.dense(64, 40, feat.data(), dw.data(), b.data(), true, d.data());
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_TRUE(std::isfinite(d[0]));
}

INSTANTIATE_TEST_SUITE_P(Isa, FastKernels, ::testing::ValuesIn(AvailableIsas()),
                         [](const auto& info) { return std::string(hk::IsaName(info.param)); });

}  // namespace
