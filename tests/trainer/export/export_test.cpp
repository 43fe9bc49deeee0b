// A network exported by the trainer and run by the runtime (Policy::Infer)
// reproduces the trainer's forward pass: normalisation, resize, conv trunk,
// spatial softmax, FK tool position, dense layers and both trajectory heads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/trainer/export/model_export.h"
#include "hndp/trainer/nn/image_input.h"
#include "hndp/trainer/nn/network.h"
#include "scratch_dir.h"

namespace hndp::trainer {
namespace {

using nn::HeadType;
using nn::NetworkSpec;

struct Case {
  HeadType head;
  int channels;
};

NetworkSpec ExportSpec(const Case& c) {
  NetworkSpec s = nn::DefaultNetworkSpec(PandaRobot(), 44, 52, c.channels, 60, 6, 30.0f);
  s.head = c.head;
  s.mean = {0.45f, 0.5f, 0.55f};
  s.std = {0.25f, 0.2f, 0.3f};
  s.vanilla_knots = 12;
  s.goal_scale = {0.3f, 0.2f, 0.3f, 0.2f, 0.3f, 0.3f, 0.4f};
  s.traj_scale.assign(7, 0.25f);
  return s;
}

class ExportParity : public ::testing::TestWithParam<Case> {};

TEST_P(ExportParity, RuntimeReproducesTrainerForward) {
  const NetworkSpec spec = ExportSpec(GetParam());
  nn::Network<float> net(spec);
  net.Initialize(21, /*head_gain=*/1.0);
  net.parameters()[net.temperature_offset()] = 0.35f;  // a trained-looking temperature
  const hndp::test::ScratchDir dir("export_test");
  const std::string path = dir / (std::string("export_") + nn::HeadTypeName(spec.head) + ".hndp");
  ExportInfo info;
  info.task = "test";
  ExportModel(net, info, path);

  auto model = std::make_shared<Model>();
  const Status load = Model::Load(path.c_str(), model.get());
  ASSERT_TRUE(load.ok()) << load.message();
  std::unique_ptr<Policy> policy;
  PolicyOptions options;
  options.check_safety = false;  // random weights: numerics only
  ASSERT_TRUE(Policy::Create(model, &policy, options).ok());

  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pixel(0, 255);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  auto ws = net.MakeWorkspace();
  // Model-size images, and two that the runtime and trainer must resize.
  const int sizes[][2] = {{52, 44}, {52, 44}, {52, 44}, {80, 60}, {37, 29}};
  for (int k = 0; k < 5; ++k) {
    const int w = sizes[k][0], h = sizes[k][1], c = spec.image_channels;
    std::vector<uint8_t> image(size_t(w) * h * c);
    // Smooth blobs plus noise, so that the softmax has structure to find.
    const double bx = w * (0.2 + 0.6 * (k % 3) / 2.0), by = h * (0.3 + 0.1 * k);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < c; ++ch) {
          const double blob = 200 * std::exp(-((x - bx) * (x - bx) + (y - by) * (y - by)) / 30.0);
          image[(size_t(y) * w + x) * c + ch] = uint8_t(std::min(255.0, blob + 0.2 * pixel(rng)));
        }
    double q[7], dq[7];
    std::vector<float> qf(7), dqf(7);
    for (int d = 0; d < 7; ++d) {
      qf[d] = float(kPandaHome[d] + jitter(rng));
      q[d] = qf[d];  // the same joint angles in both
      dqf[d] = k == 2 ? float(0.1 * jitter(rng)) : 0.0f;
      dq[d] = dqf[d];
    }
    const std::vector<float> input = nn::PrepareImage(image.data(), w, h, c, 0, spec);
    net.Forward({input.data(), qf.data(), k == 2 ? dqf.data() : nullptr}, ws);

    TrajectoryView traj;
    const Status st = policy->Infer(ImageView{image.data(), w, h, c, 0},
                                    JointState{q, k == 2 ? dq : nullptr, 7}, &traj);
    ASSERT_TRUE(st.ok()) << st.message();
    SCOPED_TRACE("image " + std::to_string(k) + " (" + std::to_string(w) + "x" + std::to_string(h) +
                 ")");
    ASSERT_EQ(policy->feature_count(), int(ws.features.size()));
    for (size_t i = 0; i < ws.features.size(); ++i)
      ASSERT_NEAR(policy->features()[i], ws.features[i], 1e-4) << "feature " << i;
    const std::vector<float>& o = ws.head_output();
    for (size_t i = 0; i < o.size(); ++i)
      ASSERT_NEAR(policy->head_output()[i], o[i], 1e-4 * (1 + std::abs(o[i]))) << "head " << i;
    ASSERT_EQ(traj.points * traj.dof, int(ws.position.size()));
    for (size_t i = 0; i < ws.position.size(); ++i)
      ASSERT_NEAR(traj.position[i], ws.position[i], 1e-4) << "position " << i;
    if (spec.head == HeadType::kNdp) {
      for (size_t i = 0; i < ws.velocity.size(); ++i)
        ASSERT_NEAR(traj.velocity[i], ws.velocity[i], 1e-4 * (1 + std::abs(ws.velocity[i])))
            << "velocity " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Heads, ExportParity,
                         ::testing::Values(Case{HeadType::kNdp, 3}, Case{HeadType::kNdp, 1},
                                           Case{HeadType::kVanilla, 3}),
                         [](const auto& info) {
                           return std::string(nn::HeadTypeName(info.param.head)) + "_c" +
                                  std::to_string(info.param.channels);
                         });

TEST(Export, RefusesPretrainingHeads) {
  NetworkSpec spec = ExportSpec({HeadType::kObjectPosition, 3});
  nn::Network<float> net(spec);
  try {
    ToModelSpec(net, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object_position"), std::string::npos) << e.what();
  }
  ExportInfo bad;
  bad.joint_names = {"a", "b"};
  EXPECT_THROW(ToModelSpec(nn::Network<float>(ExportSpec({HeadType::kNdp, 3})), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace hndp::trainer
