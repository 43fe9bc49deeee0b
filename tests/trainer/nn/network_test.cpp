// The assembled network: whole-network gradients against finite differences
// for every head, deterministic minibatch gradients for any thread count,
// seeded initialisation, head replacement, and a tiny training run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "gradient_check.h"
#include "hndp/kinematics.h"
#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/nn/losses.h"
#include "hndp/trainer/nn/minibatch.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::nn {
namespace {

using test::GradientError;
using test::RandomVector;
using test::SomeIndices;

NetworkSpec SmallSpec(HeadType head, int channels = 1) {
  NetworkSpec s = DefaultNetworkSpec(PandaRobot(), 15, 17, channels, 20, 4);
  s.convs = {{4, 5, 2, 1}, {3, 3, 1, 0}};
  s.hidden = {6, 5};
  s.head = head;
  s.dmp.forcing = ForcingMode::kUnscaled;
  s.vanilla_knots = 5;
  s.weight_scale.assign(7, 20.0f);
  return s;
}

std::vector<double> Home() { return std::vector<double>(kPandaHome, kPandaHome + kPandaDof); }

// Per-head loss on the network's outputs; sets the output gradients.
double HeadLoss(const NetworkSpec& spec, Network<double>::Workspace& ws,
                const std::vector<double>& target) {
  switch (spec.head) {
    case HeadType::kNdp:
    case HeadType::kVanilla: {
      double l = TrajectoryMse(ws.position.data(), target.data(), spec.dmp.points, spec.dof(), 1.0,
                               ws.d_position.data());
      l += VelocityMse(ws.position.data(), target.data(), spec.dmp.points, spec.dof(), 0.05, 0.01,
                       ws.d_position.data());
      return l;
    }
    case HeadType::kObjectPosition:
      return Mse(ws.head_output().data(), target.data(), 3, ws.d_head.data());
    case HeadType::kDigitClass:
      return CrossEntropy(ws.head_output().data(), spec.classes, 3, ws.d_head.data());
  }
  return 0;
}

class NetworkHeads : public ::testing::TestWithParam<HeadType> {};

TEST_P(NetworkHeads, WholeNetworkGradientMatchesFiniteDifferences) {
  const NetworkSpec spec = SmallSpec(GetParam(), 3);
  Network<double> net(spec);
  net.Initialize(11, /*head_gain=*/1.0);
  net.parameters()[net.temperature_offset()] = 0.4;
  std::mt19937_64 rng(12);
  const auto image = RandomVector(15 * 17 * 3, rng);
  auto q = Home();
  const auto dq = RandomVector(7, rng, -0.1, 0.1);
  const auto target = RandomVector(std::max(spec.dmp.points * 7, 3), rng);
  auto ws = net.MakeWorkspace();
  const SampleInput<double> in{image.data(), q.data(), dq.data()};
  auto loss = [&] {
    net.Forward(in, ws);
    ws.ZeroOutputGradients();
    return HeadLoss(spec, ws, target);
  };
  loss();
  std::vector<double> grad(net.parameter_count(), 0.0);
  net.Backward(in, ws, grad.data());
  std::vector<double>& p = net.parameters();
  // Each layer separately, so a wrong layer cannot hide behind a big one.
  std::vector<int> starts;
  for (size_t i = 0; i < spec.convs.size(); ++i) starts.push_back(net.conv_offset(i));
  starts.push_back(net.temperature_offset());
  for (int i = 0; i < net.dense_count(); ++i) starts.push_back(net.dense_offset(i));
  starts.push_back(net.parameter_count());
  for (size_t l = 0; l + 1 < starts.size(); ++l) {
    std::vector<size_t> idx;
    for (size_t i : SomeIndices(starts[l + 1] - starts[l], 60, rng)) idx.push_back(starts[l] + i);
    const double err = GradientError(p, grad, loss, idx, 1e-5);
    EXPECT_LT(err, 1e-6) << "layer block " << l;
  }
}

INSTANTIATE_TEST_SUITE_P(Heads, NetworkHeads,
                         ::testing::Values(HeadType::kNdp, HeadType::kVanilla,
                                           HeadType::kObjectPosition, HeadType::kDigitClass),
                         [](const auto& info) { return std::string(HeadTypeName(info.param)); });

TEST(Network, PaperDefaultShapes) {
  const NetworkSpec s = DefaultNetworkSpec(PandaRobot(), 224, 224, 3, 350, 10);
  Network<float> net(s);
  EXPECT_EQ(s.feature_count(), 74);
  EXPECT_EQ(net.conv(2).shape().out_h(), 101);
  EXPECT_EQ(s.head_outputs(), 7 * 11);
  const int expected = (64 * 7 * 7 * 3 + 64) + (32 * 5 * 5 * 64 + 32) + (32 * 5 * 5 * 32 + 32) + 1 +
                       (74 * 40 + 40) + (40 * 40 + 40) + (40 * 77 + 77);
  EXPECT_EQ(net.parameter_count(), expected);
}

TEST(Network, ToolPositionFeatureIsForwardKinematics) {
  Network<float> net(SmallSpec(HeadType::kNdp));
  std::vector<float> q(7, 0.0f), p(3);
  net.ToolPosition(q.data(), p.data());
  // Franka's modified DH (docs/TASKS.md "Conventions"): all-zero joints put
  // the flange at (0.088, 0, 0.926).
  EXPECT_NEAR(p[0], 0.088f, 1e-4f);
  EXPECT_NEAR(p[1], 0.0f, 1e-4f);
  EXPECT_NEAR(p[2], 0.926f, 1e-4f);
}

TEST(Network, SeededInitialisationIsReproducible) {
  Network<float> a(SmallSpec(HeadType::kNdp)), b(SmallSpec(HeadType::kNdp)),
      c(SmallSpec(HeadType::kNdp));
  a.Initialize(5);
  b.Initialize(5);
  c.Initialize(6);
  EXPECT_EQ(0, std::memcmp(a.parameters().data(), b.parameters().data(),
                           a.parameters().size() * sizeof(float)));
  EXPECT_NE(a.parameters(), c.parameters());
}

TEST(Network, WithHeadKeepsTheTrunk) {
  Network<float> pre(SmallSpec(HeadType::kObjectPosition));
  pre.Initialize(1);
  Network<float> policy = pre.WithHead(SmallSpec(HeadType::kNdp), 2);
  ASSERT_EQ(pre.trunk_parameter_count(), policy.trunk_parameter_count());
  for (int i = 0; i < pre.trunk_parameter_count(); ++i)
    ASSERT_EQ(pre.parameters()[i], policy.parameters()[i]);
  EXPECT_EQ(policy.parameter_count() - policy.trunk_parameter_count(), 5 * 35 + 35);
  NetworkSpec other = SmallSpec(HeadType::kNdp);
  other.hidden = {7, 5};
  EXPECT_THROW(pre.WithHead(other, 2), std::invalid_argument);
}

TEST(Network, UnitScaleLastHiddenLayerGivesUnitRmsFeaturesAndKeepsTheirShape) {
  Network<double> net(SmallSpec(HeadType::kDigitClass));
  net.Initialize(4);
  const int pixels = 15 * 17;
  std::mt19937_64 rng(20);
  std::vector<std::vector<double>> images;
  for (int k = 0; k < 12; ++k) images.push_back(RandomVector(pixels, rng));
  const std::vector<double> q = Home();
  std::vector<SampleInput<double>> inputs;
  for (const auto& img : images) inputs.push_back({img.data(), q.data(), nullptr});
  const int layer = net.dense_count() - 2, units = net.dense(layer).out();
  auto features = [&](const Network<double>& n) {
    std::vector<std::vector<double>> f;
    auto ws = n.MakeWorkspace();
    for (const auto& x : inputs) {
      n.Forward(x, ws);
      f.push_back(ws.dense_out[layer]);
    }
    return f;
  };
  const auto before = features(net);
  net.UnitScaleLastHiddenLayer(inputs);
  const auto after = features(net);
  int live = 0;
  for (int j = 0; j < units; ++j) {
    double sq = 0, sq_before = 0;
    for (size_t k = 0; k < inputs.size(); ++k)
      sq += after[k][j] * after[k][j], sq_before += before[k][j] * before[k][j];
    if (sq_before == 0) continue;  // dead on these inputs: left alone
    ++live;
    EXPECT_NEAR(std::sqrt(sq / double(inputs.size())), 1.0, 1e-9) << "unit " << j;
    const double factor = std::sqrt(sq_before / double(inputs.size()));
    for (size_t k = 0; k < inputs.size(); ++k)
      EXPECT_NEAR(after[k][j] * factor, before[k][j], 1e-9) << "unit " << j << " sample " << k;
  }
  EXPECT_GT(live, 0);
}

TEST(NetworkSpec, JsonRoundTripAndErrors) {
  NetworkSpec s = SmallSpec(HeadType::kVanilla, 3);
  s.mean = {0.4f, 0.5f, 0.6f};
  const nlohmann::json j = s;
  const NetworkSpec r = j.get<NetworkSpec>();
  EXPECT_EQ(nlohmann::json(r), j);
  EXPECT_EQ(r.robot.links[3].a, s.robot.links[3].a);
  nlohmann::json bad = j;
  bad["head"] = "mlp";
  try {
    (void)bad.get<NetworkSpec>();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("head 'mlp'"), std::string::npos) << e.what();
  }
  bad = j;
  bad["dmp"].erase("points");
  try {
    (void)bad.get<NetworkSpec>();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("field 'dmp'"), std::string::npos) << e.what();
  }
  NetworkSpec tiny = s;
  tiny.image_height = 4;
  EXPECT_NE(tiny.Validate().find("output would be empty"), std::string::npos);
}

// Synthetic task: a bright blob's column decides the goal of joint 0.
struct BlobData {
  std::vector<std::vector<float>> images, targets;
  std::vector<float> q;
};

BlobData MakeBlobData(const NetworkSpec& spec, int n, uint64_t seed) {
  BlobData d;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  d.q.assign(kPandaHome, kPandaHome + 7);
  const int h = spec.image_height, w = spec.image_width, T = spec.dmp.points;
  for (int k = 0; k < n; ++k) {
    const double cx = 2 + u(rng) * (w - 5), cy = 2 + u(rng) * (h - 5);
    std::vector<float> im(h * w);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        im[y * w + x] = float(std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / 4.0));
    d.images.push_back(im);
    const double goal = 0.6 * (cx / w - 0.5);
    std::vector<float> traj(T * 7);
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < 7; ++j) {
        const double a = double(t + 1) / T, s = a * a * (3 - 2 * a);
        traj[t * 7 + j] = d.q[j] + float(j == 0 ? goal * s : 0.0);
      }
    d.targets.push_back(traj);
  }
  return d;
}

double TrainBlob(Network<float>& net, const BlobData& d, int threads, int steps) {
  MinibatchTrainer<float> trainer(&net, threads);
  Adam adam(net.parameter_count(), AdamOptions{3e-3});
  const int n = int(d.images.size());
  auto input = [&](int i) { return SampleInput<float>{d.images[i].data(), d.q.data(), nullptr}; };
  auto loss = [&](int i, Network<float>::Workspace& ws) {
    return double(TrajectoryMse(ws.position.data(), d.targets[i].data(), net.spec().dmp.points, 7,
                                1.0f, ws.d_position.data()));
  };
  double last = 0;
  for (int s = 0; s < steps; ++s) {
    last = trainer.ComputeGradient(n, input, loss);
    adam.Step(net.parameters().data(), trainer.gradient().data());
  }
  return last;
}

TEST(Minibatch, GradientIsTheSampleMeanAndIndependentOfThreads) {
  NetworkSpec spec = SmallSpec(HeadType::kNdp);
  spec.image_height = spec.image_width = 16;
  Network<float> net(spec);
  net.Initialize(3, 1.0);
  const BlobData d = MakeBlobData(spec, 7, 4);
  auto input = [&](int i) { return SampleInput<float>{d.images[i].data(), d.q.data(), nullptr}; };
  auto loss = [&](int i, Network<float>::Workspace& ws) {
    return double(TrajectoryMse(ws.position.data(), d.targets[i].data(), spec.dmp.points, 7, 1.0f,
                                ws.d_position.data()));
  };
  MinibatchTrainer<float> one(&net, 1), three(&net, 3);
  const double l1 = one.ComputeGradient(7, input, loss);
  const double l3 = three.ComputeGradient(7, input, loss);
  EXPECT_EQ(l1, l3);
  ASSERT_EQ(one.gradient().size(), three.gradient().size());
  EXPECT_EQ(0, std::memcmp(one.gradient().data(), three.gradient().data(),
                           one.gradient().size() * sizeof(float)));
  // Mean of single-sample gradients.
  std::vector<double> mean(net.parameter_count(), 0.0);
  for (int i = 0; i < 7; ++i) {
    one.ComputeGradient(
        1, [&](int) { return input(i); },
        [&](int, Network<float>::Workspace& ws) { return loss(i, ws); });
    for (size_t k = 0; k < mean.size(); ++k) mean[k] += one.gradient()[k] / 7.0;
  }
  three.ComputeGradient(7, input, loss);
  for (size_t k = 0; k < mean.size(); ++k)
    ASSERT_NEAR(three.gradient()[k], mean[k], 1e-5 * (1 + std::abs(mean[k]))) << k;
}

TEST(Minibatch, TrainingFitsTheBlobTaskAndIsByteReproducible) {
  NetworkSpec spec = SmallSpec(HeadType::kNdp);
  spec.image_height = spec.image_width = 16;
  spec.convs = {{6, 3, 1, 0}, {4, 3, 1, 0}};
  spec.hidden = {16, 16};
  const BlobData d = MakeBlobData(spec, 12, 5);
  Network<float> a(spec), b(spec);
  a.Initialize(9);
  b.Initialize(9);
  MinibatchTrainer<float> probe(&a, 1);
  const double before = probe.ComputeGradient(
      12,
      [&](int i) {
        return SampleInput<float>{d.images[i].data(), d.q.data(), nullptr};
      },
      [&](int i, Network<float>::Workspace& ws) {
        return double(TrajectoryMse(ws.position.data(), d.targets[i].data(), spec.dmp.points, 7,
                                    1.0f, ws.d_position.data()));
      });
  const double after = TrainBlob(a, d, 2, 150);
  TrainBlob(b, d, 3, 150);
  EXPECT_LT(after, before * 0.1) << "before " << before << " after " << after;
  EXPECT_EQ(0, std::memcmp(a.parameters().data(), b.parameters().data(),
                           a.parameters().size() * sizeof(float)));
}

TEST(Adam, FirstStepAndConvergence) {
  Adam adam(2, AdamOptions{0.1});
  std::vector<float> p{1.0f, -2.0f}, g{0.5f, -4.0f};
  adam.Step(p.data(), g.data());
  // First step with bias correction moves each parameter by lr * sign(g).
  EXPECT_NEAR(p[0], 0.9f, 1e-6f);
  EXPECT_NEAR(p[1], -1.9f, 1e-6f);
  Adam opt(2, AdamOptions{0.05});
  p = {3.0f, -1.0f};
  for (int i = 0; i < 500; ++i) {
    g = {2 * (p[0] - 1), 2 * (p[1] + 2)};  // minimum at (1, -2)
    opt.Step(p.data(), g.data());
  }
  EXPECT_NEAR(p[0], 1.0f, 1e-2f);
  EXPECT_NEAR(p[1], -2.0f, 1e-2f);
  EXPECT_EQ(opt.steps(), 500);
}

}  // namespace
}  // namespace hndp::trainer::nn
