// The reference kernels (the oracle) against small cases computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "kernels/kernels.h"

namespace hk = hndp::kernels;

namespace {

TEST(ReferenceConv, ThreeByThreeInputTwoByTwoKernel) {
  // in (1 channel):  1 2 3 / 4 5 6 / 7 8 9, w = [1 2; 3 4], bias 0.5
  const float in[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const float w[4] = {1, 2, 3, 4};
  const float bias = 0.5f;
  hk::ConvShape s{3, 3, 1, 1, 2, 2, 1, 0};
  ASSERT_EQ(s.out_h(), 2);
  ASSERT_EQ(s.out_w(), 2);
  float out[4];
  hk::ref::Conv2d(s, in, w, &bias, false, out);
  // 1*1+2*2+4*3+5*4 = 37, 2+6+15+24 = 47, 4+10+21+32 = 67, 5+12+24+36 = 77
  EXPECT_FLOAT_EQ(out[0], 37.5f);
  EXPECT_FLOAT_EQ(out[1], 47.5f);
  EXPECT_FLOAT_EQ(out[2], 67.5f);
  EXPECT_FLOAT_EQ(out[3], 77.5f);
}

TEST(ReferenceConv, PaddingStrideChannelsAndRelu) {
  // 3x3x2 input: channel 0 = 1..9, channel 1 = 10 * channel 0. Two output
  // channels, 3x3 kernel, pad 1, stride 2 -> 2x2x2.
  //   out ch 0: sums channel 0 over the window (weights 1 on ch 0, 0 on ch 1)
  //   out ch 1: -0.1 * channel 1 + 100, i.e. 100 - window sum of ch 0 ... then ReLU
  float in[18];
  for (int i = 0; i < 9; ++i) in[2 * i] = float(i + 1), in[2 * i + 1] = 10.0f * float(i + 1);
  std::vector<float> w(2 * 3 * 3 * 2, 0.0f);
  for (int k = 0; k < 9; ++k) {
    w[0 * 18 + k * 2 + 0] = 1.0f;
    w[1 * 18 + k * 2 + 1] = -0.1f;
  }
  const float bias[2] = {0.0f, 20.0f};
  hk::ConvShape s{3, 3, 2, 2, 3, 3, 2, 1};
  ASSERT_EQ(s.out_h(), 2);
  float out[8];
  hk::ref::Conv2d(s, in, w.data(), bias, true, out);
  // Windows (zero outside): (0,0) 1+2+4+5 = 12, (0,1) 2+3+5+6 = 16,
  // (1,0) 4+5+7+8 = 24, (1,1) 5+6+8+9 = 28. Channel 1: max(0, 20 - window).
  const float expect[8] = {12, 8, 16, 4, 24, 0, 28, 0};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(out[i], expect[i], 1e-5f) << i;
}

TEST(ReferenceDense, MatchesHandComputation) {
  const float x[3] = {1, -2, 3};
  const float w[6] = {1, 2, 3, /**/ -1, 0, -1};
  const float b[2] = {0.5f, 1.0f};
  float y[2];
  hk::ref::Dense(3, 2, x, w, b, false, y);
  EXPECT_FLOAT_EQ(y[0], 1 - 4 + 9 + 0.5f);
  EXPECT_FLOAT_EQ(y[1], -1 - 3 + 1.0f);
  hk::ref::Dense(3, 2, x, w, b, true, y);
  EXPECT_FLOAT_EQ(y[1], 0.0f);
}

TEST(ReferenceSpatialSoftmax, FindsThePeakOfEachChannel) {
  // 5 rows x 9 columns, 2 channels; channel 0 peaks at (h 3, w 1), channel 1
  // at (h 0, w 8). A low temperature makes the softmax nearly a hard argmax.
  const int h = 5, w = 9, c = 2;
  std::vector<float> a(h * w * c, 0.0f);
  a[(3 * w + 1) * c + 0] = 5.0f;
  a[(0 * w + 8) * c + 1] = 5.0f;
  float out[4];
  hk::ref::SpatialSoftmax(h, w, c, 0.05f, a.data(), out);
  EXPECT_NEAR(out[0], -1.0f + 2.0f * 1 / 8, 1e-6f);  // ex_0
  EXPECT_NEAR(out[1], 1.0f, 1e-6f);                  // ex_1
  EXPECT_NEAR(out[2], -1.0f + 2.0f * 3 / 4, 1e-6f);  // ey_0
  EXPECT_NEAR(out[3], -1.0f, 1e-6f);                 // ey_1
}

TEST(ReferenceSpatialSoftmax, TemperatureWeighsTwoPeaks) {
  // 1x3 row, one channel: logits 0, 0, log(3)*t -> weights 1, 1, 3 out of 5:
  // E[X] = (-1*1 + 0*1 + 1*3) / 5 = 0.4; Y is 0 for a single row.
  const float t = 2.0f;
  const float a[3] = {0.0f, 0.0f, std::log(3.0f) * t};
  float out[2];
  hk::ref::SpatialSoftmax(1, 3, 1, t, a, out);
  EXPECT_NEAR(out[0], 0.4f, 1e-6f);
  EXPECT_EQ(out[1], 0.0f);
  // A uniform map has its expectation in the centre.
  const float flat[6] = {7, 7, 7, 7, 7, 7};
  hk::ref::SpatialSoftmax(2, 3, 1, 1.0f, flat, out);
  EXPECT_NEAR(out[0], 0.0f, 1e-7f);
  EXPECT_NEAR(out[1], 0.0f, 1e-7f);
}

TEST(ReferenceResize, UpsampleTwoByTwoToFourByFour) {
  // Half-pixel centres, 2 -> 4: source coordinate (d + 0.5) / 2 - 0.5 =
  // -0.25, 0.25, 0.75, 1.25; clamped at the borders, so the weights of the
  // (first, second) source pixel are (1,0), (.75,.25), (.25,.75), (0,1).
  const uint8_t px[4] = {0, 100, 200, 40};
  const hk::ImageU8 img{px, 2, 2, 1, 2};
  const float mean = 0.0f, std_dev = 1.0f / 255.0f;  // output = pixel value
  float out[16];
  hk::ref::ResizeNormalize(img, 4, 4, &mean, &std_dev, out);
  const float wt[4][2] = {{1, 0}, {.75f, .25f}, {.25f, .75f}, {0, 1}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const float expect =
          wt[y][0] * (wt[x][0] * 0 + wt[x][1] * 100) + wt[y][1] * (wt[x][0] * 200 + wt[x][1] * 40);
      EXPECT_NEAR(out[y * 4 + x], expect, 1e-3f) << y << "," << x;
    }
  EXPECT_NEAR(out[1 * 4 + 1], 58.75f, 1e-3f);  // .75*.25*100 + .25*.75*200 + .25*.25*40
}

TEST(ReferenceResize, DownsampleAveragesPairsAndNormalisesPerChannel) {
  // 4x2 RGB -> 2x1: source x = (d + 0.5) * 2 - 0.5 = 0.5, 2.5 (mean of pairs);
  // y = (0.5) * 2 - 0.5 = 0.5 (mean of both rows).
  uint8_t px[2 * 4 * 3];
  for (int i = 0; i < 24; ++i) px[i] = uint8_t(10 * i);
  const hk::ImageU8 img{px, 4, 2, 3, 12};
  const float mean[3] = {0.5f, 0.25f, 0.0f}, std_dev[3] = {0.5f, 0.25f, 2.0f};
  float out[6];
  hk::ref::ResizeNormalize(img, 2, 1, mean, std_dev, out);
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) {
      const int a = (2 * x) * 3 + c, b = (2 * x + 1) * 3 + c;
      const float p = (px[a] + px[b] + px[12 + a] + px[12 + b]) / 4.0f;
      EXPECT_NEAR(out[x * 3 + c], (p / 255.0f - mean[c]) / std_dev[c], 1e-5f);
    }
}

TEST(ReferenceResize, SameSizeIsANormalisedCopyHonouringRowStride) {
  uint8_t px[3 * 8];  // 3 rows of 5 gray pixels, 8 bytes apart
  for (int i = 0; i < 24; ++i) px[i] = uint8_t(i * 7 + 1);
  const hk::ImageU8 img{px, 5, 3, 1, 8};
  const float mean = 0.0f, std_dev = 1.0f;
  float out[15];
  hk::ref::ResizeNormalize(img, 5, 3, &mean, &std_dev, out);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_FLOAT_EQ(out[y * 5 + x], px[y * 8 + x] / 255.0f);
}

TEST(PackConvWeights, BlocksOfSixteenOutputChannelsZeroPadded) {
  hk::ConvShape s{4, 4, 3, 20, 2, 2, 1, 0};  // 20 outputs -> 2 blocks, 12 padded
  const size_t run = 2 * 2 * 3;
  ASSERT_EQ(hk::PackedConvWeightsFloats(s), 2 * run * 16);
  std::vector<float> w(s.weight_floats());
  for (size_t i = 0; i < w.size(); ++i) w[i] = float(i + 1);
  std::vector<float> packed(hk::PackedConvWeightsFloats(s), -1.0f);
  hk::PackConvWeights(s, w.data(), packed.data());
  for (int o = 0; o < 32; ++o)
    for (size_t k = 0; k < run; ++k) {
      const float got = packed[(o / 16) * run * 16 + k * 16 + o % 16];
      EXPECT_EQ(got, o < 20 ? w[o * run + k] : 0.0f) << o << " " << k;
    }
}

// What the benchmarks read against the FMA peak (docs/KERNELS.md "Performance").
TEST(ConvExecutedFlops, DirectCountsWholeBlocksWinogradItsGemmsAndTransforms) {
  const hk::ConvShape direct{9, 9, 3, 20, 3, 3, 2, 0};  // 4x4 outputs, 20 -> 32 lanes
  EXPECT_DOUBLE_EQ(hk::ConvExecutedFlops(direct), 2.0 * 16 * 9 * 3 * 32);
  // One 6x6 tile, 16 -> 16 channels: 36 GEMMs of 2 * 16 * 16, 12 input
  // transforms of 24 operations per input lane, 8 output transforms of 9 + 4
  // bias additions per output lane; against 2 * 4 * 25 * 16 * 16 direct.
  const hk::ConvShape wino{6, 6, 16, 16, 5, 5, 1, 0};
  EXPECT_DOUBLE_EQ(hk::ConvExecutedFlops(wino), 36.0 * 2 * 16 * 16 + 12 * 24 * 16 + 76 * 16);
  EXPECT_LT(hk::ConvExecutedFlops(wino), 0.5 * 2 * wino.macs());
  // An odd 5x5 output still needs 3x3 tiles (the edge tiles read zeros).
  const hk::ConvShape odd{9, 9, 1, 1, 5, 5, 1, 0};
  EXPECT_DOUBLE_EQ(hk::ConvExecutedFlops(odd), 9 * (36.0 * 2 * 16 * 16 + 12 * 24 * 16 + 76 * 16));
}

TEST(Dispatch, DetectedIsaIsSelectable) {
  const hk::Isa isa = hk::DetectIsa();
  EXPECT_EQ(hk::SelectKernels(isa).isa, isa);
  EXPECT_EQ(hk::SelectKernels(hk::Isa::kPortable).isa, hk::Isa::kPortable);
  EXPECT_EQ(&hk::BestKernels(), &hk::SelectKernels(isa));
  std::printf("kernels: %s\n", hk::IsaName(isa));
}

}  // namespace
