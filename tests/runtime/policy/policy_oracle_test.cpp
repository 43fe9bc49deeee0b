// Policy::Infer against an independent, double-precision implementation of the
// network semantics of helpers/NETWORK.md (resize, conv OHWI, ReLU, spatial
// softmax, robot-state concat with FK, dense, NDP/vanilla head, the step-by-
// step DMP integrator). Written from the spec, not from the runtime's code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/kinematics.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "model_test_util.h"

namespace hndp {
namespace {

using Tensor = std::vector<double>;  // HWC

struct Act {
  int h = 0, w = 0, c = 0;
  Tensor x;
};

Act OracleResize(const ModelSpec& spec, const std::vector<uint8_t>& img, int W0, int H0,
                 size_t row_bytes) {
  const ImageSpec& im = spec.image;
  Act a{im.height, im.width, im.channels, {}};
  a.x.resize(size_t(a.h) * a.w * a.c);
  auto tap = [](int d, int n_src, int n_dst, int* i0, int* i1, double* f) {
    double s = (d + 0.5) * double(n_src) / double(n_dst) - 0.5;
    if (s < 0) s = 0;
    int i = int(std::floor(s));
    *f = s - i;
    if (i >= n_src - 1) i = n_src - 1, *f = 0;
    *i0 = i;
    *i1 = std::min(i + 1, n_src - 1);
  };
  for (int y = 0; y < a.h; ++y) {
    int y0, y1;
    double fy;
    tap(y, H0, a.h, &y0, &y1, &fy);
    for (int x = 0; x < a.w; ++x) {
      int x0, x1;
      double fx;
      tap(x, W0, a.w, &x0, &x1, &fx);
      for (int c = 0; c < a.c; ++c) {
        auto p = [&](int yy, int xx) {
          return double(img[size_t(yy) * row_bytes + size_t(xx) * a.c + c]);
        };
        const double v = (1 - fy) * ((1 - fx) * p(y0, x0) + fx * p(y0, x1)) +
                         fy * ((1 - fx) * p(y1, x0) + fx * p(y1, x1));
        a.x[(size_t(y) * a.w + x) * a.c + c] = (v / 255.0 - im.mean[c]) / im.std[c];
      }
    }
  }
  return a;
}

Act OracleConv(const Act& in, const LayerSpec& l) {
  const int k = l.kernel_h, s = l.stride, p = l.padding;
  Act o{(in.h + 2 * p - k) / s + 1, (in.w + 2 * p - k) / s + 1, l.out_channels, {}};
  o.x.assign(size_t(o.h) * o.w * o.c, 0);
  for (int oy = 0; oy < o.h; ++oy)
    for (int ox = 0; ox < o.w; ++ox)
      for (int oc = 0; oc < o.c; ++oc) {
        double acc = l.bias[size_t(oc)];
        for (int ky = 0; ky < k; ++ky)
          for (int kx = 0; kx < k; ++kx) {
            const int iy = oy * s + ky - p, ix = ox * s + kx - p;
            if (iy < 0 || ix < 0 || iy >= in.h || ix >= in.w) continue;
            for (int ic = 0; ic < in.c; ++ic)
              acc += in.x[(size_t(iy) * in.w + ix) * in.c + ic] *
                     l.weights[((size_t(oc) * k + ky) * k + kx) * in.c + ic];
          }
        o.x[(size_t(oy) * o.w + ox) * o.c + oc] = acc;
      }
  return o;
}

Tensor OracleSoftmax(const Act& in, double t) {
  Tensor out(size_t(2 * in.c));
  for (int c = 0; c < in.c; ++c) {
    double mx = -1e300;
    for (int i = 0; i < in.h * in.w; ++i) mx = std::max(mx, in.x[size_t(i) * in.c + c] / t);
    double z = 0, ex = 0, ey = 0;
    for (int y = 0; y < in.h; ++y)
      for (int x = 0; x < in.w; ++x) {
        const double e = std::exp(in.x[(size_t(y) * in.w + x) * in.c + c] / t - mx);
        z += e;
        ex += e * (-1 + 2.0 * x / (in.w - 1));
        ey += e * (-1 + 2.0 * y / (in.h - 1));
      }
    out[size_t(c)] = ex / z;
    out[size_t(in.c + c)] = ey / z;
  }
  return out;
}

struct OracleResult {
  Tensor features, head;
  Tensor y;  // [T][dof]
};

OracleResult Oracle(const ModelSpec& spec, const std::vector<uint8_t>& img, int W0, int H0,
                    size_t row_bytes, const double* q, const double* dq) {
  const int dof = spec.robot.model.dof;
  OracleResult r;
  Act a = OracleResize(spec, img, W0, H0, row_bytes);
  Tensor v;
  bool spatial = true;
  for (const LayerSpec& l : spec.layers) {
    switch (l.kind) {
      case LayerKind::kConv2D:
        a = OracleConv(a, l);
        break;
      case LayerKind::kRelu:
        for (double& x : (spatial ? a.x : v)) x = std::max(0.0, x);
        break;
      case LayerKind::kTanh:
        for (double& x : (spatial ? a.x : v)) x = std::tanh(x);
        break;
      case LayerKind::kSpatialSoftmax:
        v = OracleSoftmax(a, l.temperature);
        spatial = false;
        break;
      case LayerKind::kRobotStateConcat: {
        for (int d = 0; d < dof; ++d) v.push_back(q[d]);
        Pose tool;
        EXPECT_TRUE(ForwardKinematics(spec.robot.model, q, &tool));
        for (int k = 0; k < 3; ++k) v.push_back(tool.position[k]);
        r.features = v;
        break;
      }
      case LayerKind::kDense: {
        Tensor o(size_t(l.out_features));
        for (int i = 0; i < l.out_features; ++i) {
          double acc = l.bias[size_t(i)];
          for (int k = 0; k < l.in_features; ++k)
            acc += l.weights[size_t(i) * l.in_features + k] * v[size_t(k)];
          o[size_t(i)] = acc;
        }
        v = o;
        break;
      }
    }
  }
  r.head = v;
  const HeadSpec& h = spec.head;
  r.y.resize(size_t(h.points) * dof);
  if (h.kind == HeadKind::kNdp) {
    const int N = h.n_basis;
    const DmpSettings s = test::HeadDmpSettings(spec);
    const double k = s.tau / (h.points * h.control_period);
    const size_t n = size_t(dof);
    std::vector<double> w(n * size_t(N)), g(n), y0(q, q + dof), dy0(n);
    for (int d = 0; d < dof; ++d) {
      g[size_t(d)] = q[d] + h.goal_scale[size_t(d)] * v[size_t(d * (N + 1))];
      for (int i = 0; i < N; ++i)
        w[size_t(d * N + i)] = h.weight_scale[size_t(d)] * v[size_t(d * (N + 1) + 1 + i)];
      dy0[size_t(d)] = dq ? dq[d] / k : 0.0;
    }
    DmpIntegrate<double>(s, w.data(), g.data(), y0.data(), dy0.data(), r.y.data(), nullptr,
                         nullptr);
  } else {
    for (int t = 0; t < h.points; ++t)
      for (int d = 0; d < dof; ++d) {
        double acc = 0;
        for (int kk = 0; kk < h.basis_size; ++kk)
          acc += h.basis[size_t(t) * h.basis_size + kk] * v[size_t(kk * dof + d)];
        r.y[size_t(t) * dof + d] = q[d] + h.traj_scale[size_t(d)] * acc;
      }
  }
  return r;
}

// Runs `model` (built from `spec` when null) and the oracle of `spec`.
void ExpectMatchesOracle(const ModelSpec& spec, int W0, int H0, size_t row_bytes, uint32_t seed,
                         bool reference_kernels, double tol,
                         std::shared_ptr<const Model> model = nullptr) {
  if (!model) model = test::MustLoad(spec);
  ASSERT_TRUE(model);
  PolicyOptions opt;
  opt.reference_kernels = reference_kernels;
  std::unique_ptr<Policy> policy;
  ASSERT_TRUE(Policy::Create(model, &policy, opt).ok());
  const int c = spec.image.channels;
  const auto img = test::TestImage(W0, H0, c, seed, row_bytes);
  double q[7];
  for (int d = 0; d < 7; ++d) q[d] = kPandaHome[d] + 0.05 * std::sin(seed + d);
  TrajectoryView traj;
  Status s =
      policy->Infer(ImageView{img.data(), W0, H0, c, row_bytes}, JointState{q, nullptr, 7}, &traj);
  ASSERT_TRUE(s.ok()) << s.message();
  const OracleResult want =
      Oracle(spec, img, W0, H0, row_bytes ? row_bytes : size_t(W0) * c, q, nullptr);
  ASSERT_EQ(policy->feature_count(), int(want.features.size()));
  for (size_t i = 0; i < want.features.size(); ++i)
    EXPECT_NEAR(policy->features()[i], want.features[i], tol) << "feature " << i;
  for (size_t i = 0; i < want.head.size(); ++i)
    EXPECT_NEAR(policy->head_output()[i], want.head[i], tol) << "head output " << i;
  ASSERT_EQ(traj.points * traj.dof, int(want.y.size()));
  double worst = 0;
  for (size_t i = 0; i < want.y.size(); ++i)
    worst = std::max(worst, std::fabs(double(traj.position[i]) - want.y[i]));
  EXPECT_LT(worst, tol) << "trajectory";
}

TEST(PolicyOracle, SmallRgbSameSizeInput) {
  ExpectMatchesOracle(test::SmallSpec(1), 16, 16, 0, 1, false, 1e-4);
}

TEST(PolicyOracle, SmallRgbDownscaledNonIntegerRatioWithRowPadding) {
  ExpectMatchesOracle(test::SmallSpec(2), 37, 29, 37 * 3 + 5, 2, false, 1e-4);
}

TEST(PolicyOracle, SmallGrayUpscaled) {
  ExpectMatchesOracle(test::SmallSpec(3, 1), 9, 11, 0, 3, false, 1e-4);
}

TEST(PolicyOracle, ReferenceKernelsToo) {
  ExpectMatchesOracle(test::SmallSpec(4), 40, 30, 0, 4, true, 1e-4);
}

TEST(PolicyOracle, UnscaledForcingAndSubsteps) {
  ModelSpec spec = test::SmallSpec(5);
  spec.head.forcing_scaled = false;
  spec.head.substeps = 3;
  spec.head.a_z = 20;
  ExpectMatchesOracle(spec, 16, 16, 0, 5, false, 1e-4);
}

TEST(PolicyOracle, VanillaHeadWithTimeBasis) {
  ExpectMatchesOracle(test::VanillaSmallSpec(6), 20, 20, 0, 6, false, 1e-4);
}

TEST(PolicyOracle, TanhLayersInAnImageModel) {
  ModelSpec spec = test::SmallSpec(10);
  spec.layers[3] = LayerSpec::Tanh("conv2_tanh");  // on an image-shaped activation
  spec.layers[7] = LayerSpec::Tanh("fc1_tanh");
  ExpectMatchesOracle(spec, 16, 16, 0, 10, false, 1e-4);
  ExpectMatchesOracle(spec, 20, 12, 0, 11, true, 1e-4);
}

// A checked-in small image model (tests/data/model/vN_small.hndp): the file's
// model against the oracle of the spec rebuilt from what the file holds.
void ExpectCheckedInSmallModelMatches(const char* file) {
  const std::string path = std::string(HNDP_TEST_DATA_DIR) + "/model/" + file;
  auto model = std::make_shared<Model>();
  ASSERT_TRUE(Model::Load(path.c_str(), model.get()).ok());
  ModelSpec spec = SmallModelSpec(PandaRobotSpec(), model->image().channels);
  spec.image = model->image();
  const HeadInfo& h = model->head();
  spec.head.goal_scale.assign(h.goal_scale, h.goal_scale + h.dof);
  spec.head.weight_scale.assign(h.weight_scale, h.weight_scale + h.dof);
  for (int i = 0; i < model->layer_count(); ++i) {
    const LayerInfo& L = model->layer(i);
    spec.layers[size_t(i)].kind = L.kind;
    spec.layers[size_t(i)].weights.assign(L.weights, L.weights + L.weight_count);
    if (L.bias) spec.layers[size_t(i)].bias.assign(L.bias, L.bias + L.output.c);
    spec.layers[size_t(i)].temperature = L.temperature;
  }
  ExpectMatchesOracle(spec, 64, 48, 0, 9, false, 1e-4, model);
}

TEST(PolicyOracle, CheckedInVersion1Model) { ExpectCheckedInSmallModelMatches("v1_small.hndp"); }

TEST(PolicyOracle, CheckedInVersion2Model) { ExpectCheckedInSmallModelMatches("v2_small.hndp"); }

// Full size: the paper's 224x224 RGB network (fast kernels) and 100x100 gray.
TEST(PolicyOracle, FullSizeWriteNetwork) {
  ExpectMatchesOracle(test::FullSpec(Task::kWrite, 8), 128, 128, 0, 8, false, 1e-4);
}

TEST(PolicyOracle, FullSizeScoopFastMatchesReferenceKernels) {
  auto model = test::MustLoad(test::FullSpec(Task::kScoop, 9));
  ASSERT_TRUE(model);
  std::unique_ptr<Policy> fast, ref;
  PolicyOptions o;
  ASSERT_TRUE(Policy::Create(model, &fast).ok());
  o.reference_kernels = true;
  ASSERT_TRUE(Policy::Create(model, &ref, o).ok());
  const auto img = test::TestImage(320, 240, 3, 9);
  TrajectoryView a, b;
  const JointState js{kPandaHome, nullptr, 7};
  ASSERT_TRUE(fast->Infer(ImageView{img.data(), 320, 240, 3, 0}, js, &a).ok());
  ASSERT_TRUE(ref->Infer(ImageView{img.data(), 320, 240, 3, 0}, js, &b).ok());
  for (int i = 0; i < fast->feature_count(); ++i)
    EXPECT_NEAR(fast->features()[i], ref->features()[i], 1e-5) << i;
  for (int i = 0; i < a.points * a.dof; ++i) ASSERT_NEAR(a.position[i], b.position[i], 1e-5) << i;
}

}  // namespace
}  // namespace hndp
