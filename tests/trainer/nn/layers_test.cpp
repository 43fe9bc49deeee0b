// Forward against direct definitions and backward against central finite
// differences (double) for conv2d, ReLU, spatial softmax (incl. temperature),
// dense and the losses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "gradient_check.h"
#include "hndp/trainer/nn/conv2d.h"
#include "hndp/trainer/nn/dense.h"
#include "hndp/trainer/nn/gemm.h"
#include "hndp/trainer/nn/losses.h"
#include "hndp/trainer/nn/relu.h"
#include "hndp/trainer/nn/spatial_softmax.h"

namespace hndp::trainer::nn {
namespace {

using test::Dot;
using test::GradientError;
using test::RandomVector;
using test::SomeIndices;

// Direct 7-loop convolution: the definition in conv2d.h.
std::vector<double> DirectConv(const Conv2dShape& s, const std::vector<double>& p,
                               const std::vector<double>& in) {
  std::vector<double> out(s.out_size());
  for (int oy = 0; oy < s.out_h(); ++oy)
    for (int ox = 0; ox < s.out_w(); ++ox)
      for (int o = 0; o < s.out_c; ++o) {
        double acc = p[s.weight_count() + o];
        for (int ky = 0; ky < s.kernel; ++ky)
          for (int kx = 0; kx < s.kernel; ++kx)
            for (int i = 0; i < s.in_c; ++i) {
              const int iy = oy * s.stride - s.pad + ky, ix = ox * s.stride - s.pad + kx;
              if (iy < 0 || ix < 0 || iy >= s.in_h || ix >= s.in_w) continue;
              acc += p[((o * s.kernel + ky) * s.kernel + kx) * s.in_c + i] *
                     in[(iy * s.in_w + ix) * s.in_c + i];
            }
        out[(oy * s.out_w() + ox) * s.out_c + o] = acc;
      }
  return out;
}

// Gemm<float> on the current kernel against a double loop.
void CheckGemmAgainstReference() {
  std::mt19937_64 rng(10);
  const int shapes[][3] = {{1, 1, 1},     {7, 5, 3},      {13, 33, 17}, {100, 40, 300},
                           {97, 1030, 9}, {200, 64, 257}, {48, 64, 31}, {35, 70, 1600}};
  for (const auto& sh : shapes)
    for (int t = 0; t < 4; ++t)
      for (float beta : {0.0f, 1.0f, 0.5f}) {
        const int m = sh[0], n = sh[1], k = sh[2];
        const bool ta = t & 1, tb = t & 2;
        const int lda = (ta ? m : k) + 3, ldb = (tb ? k : n) + 1, ldc = n + 2;
        const auto a = RandomVector(size_t(ta ? k : m) * lda, rng);
        const auto b = RandomVector(size_t(tb ? n : k) * ldb, rng);
        auto c0 = RandomVector(size_t(m) * ldc, rng);
        // beta 0 ignores what c held, NaNs included (but not the padding columns).
        if (beta == 0.0f)
          for (int i = 0; i < m; ++i)
            for (int j = 0; j < n; ++j) c0[size_t(i) * ldc + j] = std::nan("");
        std::vector<float> af(a.begin(), a.end()), bf(b.begin(), b.end()), cf(c0.begin(), c0.end());
        Gemm<float>(ta ? Op::kTranspose : Op::kNone, tb ? Op::kTranspose : Op::kNone, m, n, k, 1.5f,
                    af.data(), lda, bf.data(), ldb, beta, cf.data(), ldc);
        for (int i = 0; i < m; ++i)
          for (int j = 0; j < n; ++j) {
            double ref = beta == 0.0f ? 0.0 : beta * double(float(c0[size_t(i) * ldc + j]));
            for (int p = 0; p < k; ++p)
              ref += 1.5 * double(af[ta ? size_t(p) * lda + i : size_t(i) * lda + p]) *
                     double(bf[tb ? size_t(j) * ldb + p : size_t(p) * ldb + j]);
            ASSERT_NEAR(cf[size_t(i) * ldc + j], ref, 1e-5 * (k + 1) + 1e-5 * std::abs(ref))
                << GemmKernelName() << " m " << m << " n " << n << " k " << k << " t " << t;
          }
        // Padding columns between rows are left alone.
        if (ldc > n) {
          ASSERT_EQ(cf[n], float(c0[n]));
        }
      }
}

// The float GEMM against a double loop, on every kernel this CPU runs (the
// packed AVX-512 and AVX2 ones, Eigen): all transposes, edges of the register
// and cache blocks and of the packing transposes, strided operands, beta.
TEST(Gemm, FloatKernelMatchesReference) {
  int kernels = 0;
  for (const char* kernel : {"avx512", "avx2", "eigen"}) {
    if (!UseGemmKernel(kernel)) continue;
    ++kernels;
    SCOPED_TRACE(kernel);
    CheckGemmAgainstReference();
  }
  UseGemmKernel("");
  EXPECT_GE(kernels, 1);
  EXPECT_FALSE(UseGemmKernel("neon"));
}

// The AVX-512 and AVX2 kernels give the same bits (each C element is summed
// in k order within the same k blocks; only the register tile differs), so
// which one start-up measurement picks does not change a trained model.
TEST(Gemm, PackedKernelsGiveTheSameBits) {
  if (!UseGemmKernel("avx512") || !UseGemmKernel("avx2")) {
    UseGemmKernel("");
    GTEST_SKIP() << "needs both AVX-512 and AVX2 (" << GemmKernelName() << ")";
  }
  std::mt19937_64 rng(12);
  struct Shape {
    int m, n, k;
  };
  for (const Shape sh : {Shape{13, 5, 7}, Shape{97, 64, 600}, Shape{200, 1030, 300},
                         Shape{8, 33, 1}, Shape{163, 32, 1601}})
    for (int t = 0; t < 4; ++t)
      for (float beta : {0.0f, 1.0f, 0.5f}) {
        const bool ta = t & 1, tb = t & 2;
        const auto a = RandomVector(size_t(sh.m) * sh.k, rng);
        const auto b = RandomVector(size_t(sh.k) * sh.n, rng);
        const auto c0 = RandomVector(size_t(sh.m) * sh.n, rng);
        const std::vector<float> af(a.begin(), a.end()), bf(b.begin(), b.end());
        std::vector<float> c[2];
        int i = 0;
        for (const char* kernel : {"avx512", "avx2"}) {
          UseGemmKernel(kernel);
          c[i].assign(c0.begin(), c0.end());
          Gemm<float>(ta ? Op::kTranspose : Op::kNone, tb ? Op::kTranspose : Op::kNone, sh.m, sh.n,
                      sh.k, 0.75f, af.data(), ta ? sh.m : sh.k, bf.data(), tb ? sh.k : sh.n, beta,
                      c[i].data(), sh.n);
          ++i;
        }
        ASSERT_EQ(0, std::memcmp(c[0].data(), c[1].data(), sizeof(float) * c[0].size()))
            << "m " << sh.m << " n " << sh.n << " k " << sh.k << " t " << t << " beta " << beta;
      }
  // And a convolution's forward and backward (patches read from the image,
  // the weight gradient's operand written in each kernel's packed layout).
  for (const Conv2dShape cs :
       {Conv2dShape{41, 37, 3, 64, 7, 2, 0}, Conv2dShape{23, 21, 64, 32, 5, 1, 0}}) {
    const auto p = RandomVector(cs.param_count(), rng), in = RandomVector(cs.in_size(), rng),
               dout = RandomVector(cs.out_size(), rng);
    const std::vector<float> pf(p.begin(), p.end()), inf(in.begin(), in.end()),
        df(dout.begin(), dout.end());
    std::vector<float> out[2], din[2], dp[2], scratch;
    for (int i = 0; i < 2; ++i) {
      UseGemmKernel(i == 0 ? "avx512" : "avx2");
      out[i].resize(cs.out_size());
      din[i].resize(cs.in_size());
      dp[i].assign(cs.param_count(), 0.0f);
      Conv2d<float>(cs).Forward(pf.data(), inf.data(), out[i].data(), scratch);
      Conv2d<float>(cs).Backward(pf.data(), inf.data(), df.data(), din[i].data(), dp[i].data(),
                                 scratch);
    }
    ASSERT_EQ(0, std::memcmp(out[0].data(), out[1].data(), sizeof(float) * out[0].size()));
    ASSERT_EQ(0, std::memcmp(din[0].data(), din[1].data(), sizeof(float) * din[0].size()));
    ASSERT_EQ(0, std::memcmp(dp[0].data(), dp[1].data(), sizeof(float) * dp[0].size()));
  }
  UseGemmKernel("");
}

// A left operand read from runs (an unpadded convolution's patches) gives the
// bits of the same operand written out, on every packing kernel: runs shorter
// and longer than a transpose (8) and than a k block (256), ragged row panels
// and column blocks, alpha and beta.
TEST(Gemm, RunRowsGiveTheBitsOfTheOperandWrittenOut) {
  std::mt19937_64 rng(11);
  const auto image = RandomVector(200000, rng);
  const std::vector<float> imf(image.begin(), image.end());
  struct Shape {
    int m, n, run, runs;
    long stride;
  };
  const Shape shapes[] = {{13, 5, 21, 7, 690},
                          {97, 64, 320, 5, 6720},
                          {50, 33, 3, 3, 9},
                          {8, 1030, 9, 1, 9},
                          {163, 32, 160, 5, 3232}};
  int kernels = 0;
  for (const char* kernel : {"avx512", "avx2"}) {
    if (!UseGemmKernel(kernel) || PackedBLayout().nr == 0) continue;
    ++kernels;
    for (const Shape& sh : shapes)
      for (float beta : {0.0f, 1.0f}) {
        SCOPED_TRACE(std::string(kernel) + " m " + std::to_string(sh.m) + " run " +
                     std::to_string(sh.run));
        const int k = sh.run * sh.runs;
        std::vector<const float*> rows(sh.m);
        std::vector<float> a(size_t(sh.m) * k);
        for (int i = 0; i < sh.m; ++i) {
          rows[i] = imf.data() + (i * 37) % 1000;
          for (int p = 0; p < k; ++p)
            a[size_t(i) * k + p] = rows[i][p / sh.run * sh.stride + p % sh.run];
        }
        const auto b = RandomVector(size_t(sh.n) * k, rng);
        const std::vector<float> bf(b.begin(), b.end());
        const auto c0 = RandomVector(size_t(sh.m) * sh.n, rng);
        std::vector<float> plain(c0.begin(), c0.end()), runs = plain;
        Gemm<float>(Op::kNone, Op::kTranspose, sh.m, sh.n, k, 0.75f, a.data(), k, bf.data(), k,
                    beta, plain.data(), sh.n);
        GemmRunRows({rows.data(), sh.run, sh.stride}, Op::kTranspose, sh.m, sh.n, k, 0.75f,
                    bf.data(), k, beta, runs.data(), sh.n);
        ASSERT_EQ(0, std::memcmp(plain.data(), runs.data(), sizeof(float) * plain.size()));
      }
  }
  UseGemmKernel("");
  if (kernels == 0)
    GTEST_SKIP() << "no packing GEMM kernel on this CPU (" << GemmKernelName() << ")";
}

class Conv2dShapes : public ::testing::TestWithParam<Conv2dShape> {};

TEST_P(Conv2dShapes, ForwardMatchesDirectConvolution) {
  const Conv2dShape s = GetParam();
  std::mt19937_64 rng(1);
  const auto p = RandomVector(s.param_count(), rng), in = RandomVector(s.in_size(), rng);
  std::vector<double> out(s.out_size()), scratch;
  Conv2d<double>(s).Forward(p.data(), in.data(), out.data(), scratch);
  const auto ref = DirectConv(s, p, in);
  for (size_t i = 0; i < out.size(); ++i) ASSERT_NEAR(out[i], ref[i], 1e-12) << i;

  // Float path (the one training uses; unpadded, a packing kernel reads the
  // patches from the image) against the double reference, on every kernel.
  const std::vector<float> pf(p.begin(), p.end()), inf(in.begin(), in.end());
  for (const char* kernel : {"avx512", "avx2", "eigen"}) {
    if (!UseGemmKernel(kernel)) continue;
    std::vector<float> outf(s.out_size()), sf;
    Conv2d<float>(s).Forward(pf.data(), inf.data(), outf.data(), sf);
    for (size_t i = 0; i < out.size(); ++i)
      ASSERT_NEAR(outf[i], ref[i], 1e-4) << kernel << " " << i;
  }
  UseGemmKernel("");
}

TEST_P(Conv2dShapes, GradientsMatchFiniteDifferences) {
  const Conv2dShape s = GetParam();
  std::mt19937_64 rng(2);
  auto p = RandomVector(s.param_count(), rng), in = RandomVector(s.in_size(), rng);
  const auto r = RandomVector(s.out_size(), rng);  // L = r . out
  Conv2d<double> conv(s);
  std::vector<double> out(s.out_size()), scratch, din(s.in_size()), dp(s.param_count(), 0.0);
  auto loss = [&] {
    conv.Forward(p.data(), in.data(), out.data(), scratch);
    return Dot(r, out);
  };
  conv.Backward(p.data(), in.data(), r.data(), din.data(), dp.data(), scratch);
  EXPECT_LT(GradientError(p, dp, loss, SomeIndices(p.size(), 300, rng)), 1e-7);
  EXPECT_LT(GradientError(in, din, loss, SomeIndices(in.size(), 300, rng)), 1e-7);
  // Backward accumulates into dparams and leaves din alone when it is null.
  std::vector<double> dp2 = dp;
  conv.Backward(p.data(), in.data(), r.data(), nullptr, dp2.data(), scratch);
  for (size_t i = 0; i < dp.size(); ++i) ASSERT_NEAR(dp2[i], 2 * dp[i], 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Shapes, Conv2dShapes,
                         ::testing::Values(Conv2dShape{9, 11, 3, 4, 3, 1, 0},
                                           Conv2dShape{13, 12, 2, 5, 7, 2, 0},
                                           Conv2dShape{8, 8, 3, 2, 5, 1, 2},
                                           Conv2dShape{10, 7, 1, 3, 3, 2, 1},
                                           Conv2dShape{6, 6, 4, 6, 1, 1, 0},
                                           Conv2dShape{80, 80, 3, 5, 7, 2, 0}));  // > 1 block

// Float backward (the one training uses: the weight gradient reads its
// im2col blocks in the kernel's packed layout) against double, on every GEMM
// kernel: a patch that is not a whole number of panels (7x7x3 = 147), more
// positions than one block and than one k block (60x60 = 3600), padding; and a
// patch wider than one column block (5x5x48 = 1200 > 1024).
TEST(Conv2d, FloatBackwardMatchesDoubleOnEveryKernel) {
  const Conv2dShape shapes[] = {{125, 125, 3, 5, 7, 2, 1}, {9, 9, 48, 3, 5, 1, 2}};
  for (const Conv2dShape& s : shapes) {
    std::mt19937_64 rng(3);
    const auto p = RandomVector(s.param_count(), rng), in = RandomVector(s.in_size(), rng);
    const auto g = RandomVector(s.out_size(), rng);
    std::vector<double> din(s.in_size()), dp(s.param_count(), 0.0), scratch;
    Conv2d<double>(s).Backward(p.data(), in.data(), g.data(), din.data(), dp.data(), scratch);
    std::vector<float> pf(p.begin(), p.end()), inf(in.begin(), in.end()), gf(g.begin(), g.end());
    for (const char* kernel : {"avx512", "avx2", "eigen"}) {
      if (!UseGemmKernel(kernel)) continue;
      SCOPED_TRACE(std::string(kernel) + " patch " + std::to_string(s.patch()));
      std::vector<float> dinf(s.in_size()), dpf(s.param_count(), 0.0f), sf;
      Conv2d<float>(s).Backward(pf.data(), inf.data(), gf.data(), dinf.data(), dpf.data(), sf);
      for (size_t i = 0; i < dp.size(); ++i)
        ASSERT_NEAR(dpf[i], dp[i], 2e-3 + 1e-5 * std::abs(dp[i])) << "dparams " << i;
      for (size_t i = 0; i < din.size(); ++i) ASSERT_NEAR(dinf[i], din[i], 1e-4) << "din " << i;
    }
    UseGemmKernel("");
  }
}

TEST(Conv2d, RejectsEmptyOutput) {
  EXPECT_THROW(Conv2d<float>(Conv2dShape{4, 4, 1, 2, 5, 1, 0}), std::invalid_argument);
  EXPECT_THROW(Conv2d<float>(Conv2dShape{8, 8, 1, 2, 3, 0, 0}), std::invalid_argument);
}

TEST(Conv2d, PaperTrunkShapesAt224) {
  // NETWORK.md: 224x224x3 -> 109x109x64 -> 105x105x32 -> 101x101x32, 1.876 GFLOP.
  const Conv2dShape a{224, 224, 3, 64, 7, 2, 0};
  const Conv2dShape b{a.out_h(), a.out_w(), 64, 32, 5, 1, 0};
  const Conv2dShape c{b.out_h(), b.out_w(), 32, 32, 5, 1, 0};
  EXPECT_EQ(a.out_h(), 109);
  EXPECT_EQ(b.out_h(), 105);
  EXPECT_EQ(c.out_w(), 101);
  EXPECT_NEAR((a.forward_flops() + b.forward_flops() + c.forward_flops()) / 1e9, 1.876, 0.002);
}

TEST(Relu, ForwardAndBackward) {
  std::vector<double> x{-2, -0.5, 0.25, 3}, dy{1, 2, 3, 4}, dx(4);
  ReluForward(x.data(), 4);
  EXPECT_EQ(x, (std::vector<double>{0, 0, 0.25, 3}));
  ReluBackward(x.data(), dy.data(), dx.data(), 4);
  EXPECT_EQ(dx, (std::vector<double>{0, 0, 3, 4}));
}

TEST(SpatialSoftmax, SharpPeakGivesItsCoordinates) {
  // One channel peaks at (h=1, w=4) of 5x6, the other at (4, 0); t small -> argmax.
  const int h = 5, w = 6, c = 2;
  std::vector<double> a(h * w * c, 0.0), out(2 * c), s;
  a[(1 * w + 4) * c + 0] = 1;
  a[(4 * w + 0) * c + 1] = 1;
  const double t = 0.01;
  SpatialSoftmax<double>(h, w, c).Forward(&t, a.data(), out.data(), s);
  EXPECT_NEAR(out[0], -1 + 2.0 * 4 / 5, 1e-12);  // ex_0
  EXPECT_NEAR(out[1], -1.0, 1e-12);              // ex_1
  EXPECT_NEAR(out[2], -1 + 2.0 * 1 / 4, 1e-12);  // ey_0
  EXPECT_NEAR(out[3], 1.0, 1e-12);               // ey_1
  // A flat map gives the centre.
  std::vector<double> flat(h * w * c, 0.3);
  const double t1 = 1;
  SpatialSoftmax<double>(h, w, c).Forward(&t1, flat.data(), out.data(), s);
  for (double v : out) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(SpatialSoftmax, GradientsIncludingTemperatureMatchFiniteDifferences) {
  const int h = 7, w = 5, c = 3;
  std::mt19937_64 rng(3);
  auto a = RandomVector(h * w * c, rng, -2, 2);
  const auto r = RandomVector(2 * c, rng);
  std::vector<double> t{0.7}, out(2 * c), s, da(a.size()), dt{0.0};
  SpatialSoftmax<double> layer(h, w, c);
  auto loss = [&] {
    layer.Forward(t.data(), a.data(), out.data(), s);
    return Dot(r, out);
  };
  loss();
  layer.Backward(t.data(), a.data(), s, out.data(), r.data(), da.data(), dt.data());
  EXPECT_LT(GradientError(a, da, loss, SomeIndices(a.size(), 1000, rng)), 1e-7);
  EXPECT_LT(GradientError(t, dt, loss, {0}), 1e-7);
  EXPECT_GT(std::abs(dt[0]), 1e-6);  // the temperature does matter
}

TEST(Dense, ForwardAndGradients) {
  std::mt19937_64 rng(4);
  Dense<double> layer(6, 4);
  auto p = RandomVector(layer.param_count(), rng), x = RandomVector(6, rng);
  const auto r = RandomVector(4, rng);
  std::vector<double> y(4), dx(6), dp(p.size(), 0.0);
  layer.Forward(p.data(), x.data(), y.data());
  for (int o = 0; o < 4; ++o) {
    double ref = p[24 + o];
    for (int i = 0; i < 6; ++i) ref += p[o * 6 + i] * x[i];
    EXPECT_NEAR(y[o], ref, 1e-14);
  }
  auto loss = [&] {
    layer.Forward(p.data(), x.data(), y.data());
    return Dot(r, y);
  };
  layer.Backward(p.data(), x.data(), r.data(), dx.data(), dp.data());
  EXPECT_LT(GradientError(p, dp, loss, SomeIndices(p.size(), 100, rng)), 1e-8);
  EXPECT_LT(GradientError(x, dx, loss, SomeIndices(x.size(), 100, rng)), 1e-8);
}

TEST(Losses, TrajectoryAndVelocityMseGradients) {
  std::mt19937_64 rng(5);
  const int points = 9, dof = 3;
  auto y = RandomVector(points * dof, rng);
  const auto target = RandomVector(points * dof, rng);
  std::vector<double> g(y.size(), 0.0);
  auto loss = [&] {
    std::vector<double> scratch(y.size(), 0.0);
    return TrajectoryMse(y.data(), target.data(), points, dof, 0.5, scratch.data()) +
           VelocityMse(y.data(), target.data(), points, dof, 0.02, 0.1, scratch.data());
  };
  const double l = TrajectoryMse(y.data(), target.data(), points, dof, 0.5, g.data()) +
                   VelocityMse(y.data(), target.data(), points, dof, 0.02, 0.1, g.data());
  EXPECT_GT(l, 0);
  EXPECT_LT(GradientError(y, g, loss, SomeIndices(y.size(), 100, rng)), 1e-7);
  // A perfect prediction costs nothing.
  std::vector<double> g0(y.size(), 0.0);
  EXPECT_EQ(TrajectoryMse(target.data(), target.data(), points, dof, 1.0, g0.data()), 0.0);
}

TEST(Losses, EndVelocityTermSeesOnlyTheTrajectoryEnd) {
  std::mt19937_64 rng(9);
  const int points = 12, dof = 2, first = 9;  // velocities of points 9..11
  auto y = RandomVector(points * dof, rng);
  const std::vector<double> target(y.size(), 0.0);  // at rest
  std::vector<double> g(y.size(), 0.0);
  const double dt = 0.02,
               l = VelocityMse(y.data(), target.data(), points, dof, dt, 1.0, g.data(), first);
  double ref = 0;
  for (int t = first; t < points; ++t)
    for (int d = 0; d < dof; ++d) ref += std::pow((y[t * dof + d] - y[(t - 1) * dof + d]) / dt, 2);
  EXPECT_NEAR(l, ref / ((points - first) * dof), 1e-9 * ref);
  // Points before first-1 get no gradient; the moving end does.
  for (int i = 0; i < (first - 1) * dof; ++i) EXPECT_EQ(g[i], 0.0) << i;
  EXPECT_NE(g[(points - 1) * dof], 0.0);
  auto loss = [&] {
    std::vector<double> scratch(y.size(), 0.0);
    return VelocityMse(y.data(), target.data(), points, dof, dt, 1.0, scratch.data(), first);
  };
  EXPECT_LT(GradientError(y, g, loss, SomeIndices(y.size(), 24, rng)), 1e-7);
}

TEST(Losses, CrossEntropyValueAndGradient) {
  std::mt19937_64 rng(6);
  auto z = RandomVector(10, rng, -3, 3);
  std::vector<double> g(10, 0.0);
  const double l = CrossEntropy(z.data(), 10, 7, g.data());
  double zsum = 0;
  for (double v : z) zsum += std::exp(v);
  EXPECT_NEAR(l, std::log(zsum) - z[7], 1e-12);
  auto loss = [&] {
    std::vector<double> s(10, 0.0);
    return CrossEntropy(z.data(), 10, 7, s.data());
  };
  EXPECT_LT(GradientError(z, g, loss, SomeIndices(10, 10, rng)), 1e-8);
  EXPECT_THROW(CrossEntropy(z.data(), 10, 10, g.data()), std::invalid_argument);
}

}  // namespace
}  // namespace hndp::trainer::nn
