// PpoModel<double>::Gradient against the PyTorch peer (tools/peers/ppo_torch.py
// record): the same PPO formulas on the same networks, float64, on fixed
// minibatches recorded with their inputs in tests/data/rl/ppo_torch_match.json.
// Loss terms and every gradient entry agree to 1e-5 (relative above 1): a
// change to any formula (surrogate, value clipping, entropy, Gaussian, the NDP
// plan, KL, L_BC) or to the parameter layout fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hndp/rl/ppo_model.h"

namespace hndp::rl {
namespace {

using nlohmann::json;

json LoadCases() {
  const std::string path = std::string(HNDP_TEST_DATA_DIR) + "/rl/ppo_torch_match.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return json::parse(in)["cases"];
}

PolicySpec SpecFrom(const json& j) {
  PolicySpec s;
  s.kind = j["kind"] == "ndp" ? PolicyKind::kNdp : PolicyKind::kGaussianMlp;
  s.observation_size = j["observation_size"];
  s.action_size = j["action_size"];
  s.hidden = j["hidden"].get<std::vector<int>>();
  if (s.kind == PolicyKind::kNdp) {
    s.dmp.dof = s.action_size;
    s.dmp.n_basis = j["n_basis"];
    s.dmp.points = j["points"];
    s.dmp.substeps_per_point = j["substeps"];
    s.dmp.a_x = j["a_x"];
    s.dmp.a_z = j["a_z"];
    s.dmp.tau = j["tau"];
    s.dmp.forcing = ForcingMode::kScaled;
    s.control_period = j["control_period"];
    s.action_scale = j["action_scale"];
    s.goal_scale = j["goal_scale"];
    s.weight_scale = j["weight_scale"];
    s.joint_position_offset = j["joint_position_offset"];
    s.joint_velocity_offset = j["joint_velocity_offset"];
  }
  return s;
}

void ExpectClose(double ours, double torch, const std::string& what) {
  EXPECT_LE(std::abs(ours - torch), 1e-5 * std::max(1.0, std::abs(torch)))
      << what << ": ours " << ours << ", torch " << torch;
}

class TorchMatch : public testing::TestWithParam<int> {};

TEST_P(TorchMatch, LossAndGradientMatchPyTorch) {
  const json c = LoadCases().at(GetParam());
  SCOPED_TRACE(c["name"].get<std::string>());
  const PolicySpec spec = SpecFrom(c["spec"]);
  const PpoModel<double> model(spec, c["spec"]["value_hidden"].get<std::vector<int>>());
  const std::vector<double> params = c["parameters"].get<std::vector<double>>();
  ASSERT_EQ(params.size(), size_t(model.param_count())) << "parameter layout";
  const json& b = c["batch"];
  auto field = [&](const json& j, const char* key) { return j[key].get<std::vector<double>>(); };
  const std::vector<double> obs_norm = field(b, "obs_norm"), obs_raw = field(b, "obs_raw"),
                            decision = field(b, "decision"), old_lp = field(b, "old_log_prob"),
                            adv = field(b, "advantage"), old_v = field(b, "old_value"),
                            ret = field(b, "ret");
  const int n = c["count"];
  const PpoBatch<double> batch{
      n,          obs_norm.data(), obs_raw.data(), decision.data(), old_lp.data(),
      adv.data(), old_v.data(),    ret.data()};
  PpoLossOptions options;
  options.clip = c["options"]["clip"];
  options.value_coef = c["options"]["value_coef"];
  options.entropy_coef = c["options"]["entropy_coef"];
  PpoExtras<double> extras;
  std::vector<double> kl_mean, kl_log_std, bc_norm, bc_raw, bc_mean;
  if (c.contains("extras")) {
    const json& e = c["extras"];
    kl_mean = field(e, "kl_mean");
    kl_log_std = field(e, "kl_log_std");
    bc_norm = field(e, "bc_obs_norm");
    bc_raw = field(e, "bc_obs_raw");
    bc_mean = field(e, "bc_target_mean");
    extras.kl_mean = kl_mean.data();
    extras.kl_log_std = kl_log_std.data();
    extras.kl_alpha = e["kl_alpha"];
    extras.bc_count = int(bc_norm.size()) / spec.observation_size;
    extras.bc_obs_norm = bc_norm.data();
    extras.bc_obs_raw = bc_raw.data();
    extras.bc_target_mean = bc_mean.data();
    extras.bc_coef = e["bc_coef"];
  }
  auto ws = model.MakeWorkspace();
  std::vector<double> grad(params.size());
  const PpoLossTerms t = model.Gradient(params.data(), batch, options, extras, ws, grad.data());
  const json& loss = c["loss"];
  ExpectClose(t.action_loss, loss["action_loss"], "action_loss");
  ExpectClose(t.value_loss, loss["value_loss"], "value_loss");
  ExpectClose(t.entropy, loss["entropy"], "entropy");
  ExpectClose(t.total, loss["total"], "total");
  if (loss.contains("kl_loss")) {
    ExpectClose(t.kl_loss, loss["kl_loss"], "kl_loss");
    ExpectClose(t.bc_loss, loss["bc_loss"], "bc_loss");
  }
  const std::vector<double> expect = c["gradient"].get<std::vector<double>>();
  ASSERT_EQ(expect.size(), grad.size());
  int bad = 0;
  for (size_t i = 0; i < grad.size() && bad < 10; ++i)
    if (std::abs(grad[i] - expect[i]) > 1e-5 * std::max(1.0, std::abs(expect[i]))) {
      ADD_FAILURE() << "gradient[" << i << "]: ours " << grad[i] << ", torch " << expect[i];
      ++bad;
    }
  // The recorded case exercises both sides of every clip.
  EXPECT_GT(t.clip_fraction, 0.2);
  EXPECT_LT(t.clip_fraction, 0.8);
}

INSTANTIATE_TEST_SUITE_P(Cases, TorchMatch, testing::Values(0, 1, 2),
                         [](const testing::TestParamInfo<int>& info) {
                           return LoadCases().at(info.param)["name"].get<std::string>();
                         });

}  // namespace
}  // namespace hndp::rl
