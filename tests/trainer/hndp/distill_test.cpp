// Distillation L_BC + alpha L_g on a synthetic task (a blob's position in the
// image decides where joints 1 and 2 go): the loss falls, both terms fall,
// and the same samples + seed give the same model bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/trainer/hndp/distill.h"
#include "hndp/trainer/nn/losses.h"

namespace hndp::trainer {
namespace {

struct Data {
  std::vector<std::vector<float>> images, local, demo;
  std::vector<float> q;
  std::vector<DistillSample> samples;
};

nn::NetworkSpec Spec() {
  nn::NetworkSpec s = nn::DefaultNetworkSpec(PandaRobot(), 16, 16, 1, 30, 5, 20.0f);
  s.convs = {{6, 3, 1, 0}, {4, 3, 1, 0}};
  s.hidden = {16, 16};
  s.dmp.forcing = ForcingMode::kUnscaled;
  return s;
}

Data MakeData(const nn::NetworkSpec& spec, int n) {
  Data d;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  d.q.assign(kPandaHome, kPandaHome + 7);
  const int h = spec.image_height, w = spec.image_width, T = spec.dmp.points;
  for (int k = 0; k < n; ++k) {
    const double cx = 3 + u(rng) * (w - 7), cy = 3 + u(rng) * (h - 7);
    std::vector<float> im(h * w);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        im[y * w + x] = float(std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / 4.0));
    d.images.push_back(im);
    std::vector<float> local(T * 7), demo(T * 7);
    for (int t = 0; t < T; ++t) {
      const double a = double(t + 1) / T, s = a * a * (3 - 2 * a);
      for (int j = 0; j < 7; ++j) {
        const double off = j == 0 ? 0.5 * (cx / w - 0.5) : j == 1 ? 0.4 * (cy / h - 0.5) : 0.0;
        local[t * 7 + j] = d.q[j] + float(off * s);
        demo[t * 7 + j] = local[t * 7 + j] + float(0.02 * std::sin(6.28 * a) * (j < 2));
      }
    }
    d.local.push_back(local);
    d.demo.push_back(demo);
  }
  for (int k = 0; k < n; ++k)
    d.samples.push_back(
        {d.images[k].data(), d.q.data(), nullptr, d.local[k].data(), d.demo[k].data()});
  return d;
}

TEST(Distill, LossFallsAndTrainingIsReproducible) {
  const nn::NetworkSpec spec = Spec();
  const Data data = MakeData(spec, 16);
  DistillOptions opt;
  opt.alpha = 0.5;
  opt.batch_size = 8;
  opt.seed = 7;
  opt.adam.learning_rate = 3e-3;
  nn::Network<float> a(spec), b(spec);
  a.Initialize(2);
  b.Initialize(2);
  DistillOptions other = opt;
  other.threads = 3;  // other thread count
  Distiller da(&a, opt), db(&b, other);
  const DistillStats before = da.Evaluate(data.samples);
  DistillStats last;
  for (int e = 0; e < 60; ++e) {
    last = da.RunEpoch(data.samples);
    db.RunEpoch(data.samples);
  }
  const DistillStats after = da.Evaluate(data.samples);
  EXPECT_EQ(last.steps, 2);
  EXPECT_NEAR(before.loss, before.l_bc + 0.5 * before.l_g, 1e-9);
  EXPECT_LT(after.loss, 0.1 * before.loss) << before.loss << " -> " << after.loss;
  EXPECT_LT(after.l_bc, 0.1 * before.l_bc);
  EXPECT_LT(after.l_g, 0.2 * before.l_g);
  EXPECT_EQ(0, std::memcmp(a.parameters().data(), b.parameters().data(),
                           a.parameters().size() * sizeof(float)));
}

// The end-at-rest term is the velocity error over the last rest_points
// points, against both targets (L_BC and alpha * L_g), added to the loss.
TEST(Distill, RestTermAddsTheEndVelocityErrorOfBothTargets) {
  const nn::NetworkSpec spec = Spec();
  const Data data = MakeData(spec, 6);
  nn::Network<float> net(spec);
  net.Initialize(2);
  DistillOptions plain;
  plain.alpha = 0.5;
  DistillOptions rest = plain;
  rest.rest_weight = 0.3;
  rest.rest_points = 5;
  const DistillStats a = Distiller(&net, plain).Evaluate(data.samples);
  const DistillStats b = Distiller(&net, rest).Evaluate(data.samples);
  const int T = spec.dmp.points, dof = spec.dof();
  const float dt = float(spec.control_period);
  auto ws = net.MakeWorkspace();
  std::vector<float> g(size_t(T) * dof);
  double expected = 0;
  for (const DistillSample& x : data.samples) {
    net.Forward({x.image, x.q, nullptr}, ws);
    expected +=
        nn::VelocityMse(ws.position.data(), x.local, T, dof, dt, 0.3f, g.data(), T - 5) +
        0.5 * nn::VelocityMse(ws.position.data(), x.demo, T, dof, dt, 0.3f, g.data(), T - 5);
  }
  expected /= double(data.samples.size());
  ASSERT_GT(expected, 0);
  EXPECT_NEAR(b.loss - a.loss, expected, 1e-4 * expected);
  EXPECT_GT(b.l_bc, a.l_bc);
  EXPECT_GT(b.l_g, a.l_g);
}

TEST(Distill, NeedsATrajectoryHead) {
  nn::NetworkSpec spec = Spec();
  spec.head = nn::HeadType::kDigitClass;
  nn::Network<float> net(spec);
  EXPECT_THROW(Distiller(&net, {}), std::invalid_argument);
}

}  // namespace
}  // namespace hndp::trainer
