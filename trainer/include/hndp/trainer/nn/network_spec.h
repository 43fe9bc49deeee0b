// What a global policy network looks like: image spec, conv trunk, spatial
// softmax, robot-state features, hidden layers and the head. JSON
// (de)serialisable so checkpoints and configs carry it. Defaults are the
// paper's (appendix): conv 7x7 s2 64, conv 5x5 32, conv 5x5 32, ReLUs,
// spatial softmax, concat q and tool position, FC 40 ReLU, FC 40 ReLU, head.
#ifndef HNDP_TRAINER_NN_NETWORK_SPEC_H_
#define HNDP_TRAINER_NN_NETWORK_SPEC_H_

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hndp/dmp.h"
#include "hndp/robot.h"

namespace hndp::trainer::nn {

struct ConvLayerSpec {
  int out_channels = 32;
  int kernel = 5;
  int stride = 1;
  int pad = 0;
};

enum class HeadType {
  kNdp,             // DMP goals + weights -> DMP rollout (the policy)
  kVanilla,         // trajectory through a fixed time basis (baselines)
  kObjectPosition,  // pretraining: 3 outputs, MSE
  kDigitClass,      // pretraining: `classes` logits, cross-entropy
};
const char* HeadTypeName(HeadType h);  // "ndp", "vanilla", "object_position", "digit_class"

struct NetworkSpec {
  // Network input (after resizing): height x width x channels, HWC, and the
  // per-channel normalisation x = (p/255 - mean[c]) / std[c].
  int image_height = 100, image_width = 100, image_channels = 1;
  std::array<float, 3> mean{0.0f, 0.0f, 0.0f};
  std::array<float, 3> std{1.0f, 1.0f, 1.0f};

  std::vector<ConvLayerSpec> convs{{64, 7, 2, 0}, {32, 5, 1, 0}, {32, 5, 1, 0}};
  float initial_temperature = 1.0f;  // spatial softmax

  // Robot-state features appended to the 2C keypoints.
  bool joint_positions = true;
  bool tool_position = true;  // FK of `robot` at q (double precision, then float)
  RobotModel robot;           // robot.dof joints

  std::vector<int> hidden{40, 40};  // dense + ReLU each

  HeadType head = HeadType::kNdp;
  // Trajectory heads: dmp.dof == robot.dof and dmp.points = T. The vanilla
  // head uses only dof and points from here.
  DmpSettings dmp;
  double control_period = 0.02;     // [s] between trajectory points (50 Hz)
  std::vector<float> goal_scale;    // NDP, per joint [rad]
  std::vector<float> weight_scale;  // NDP, per joint
  int vanilla_knots = 0;            // vanilla: K (0 = T, raw points)
  std::vector<float> traj_scale;    // vanilla, per joint [rad]
  int classes = 10;                 // digit_class

  int dof() const { return robot.dof; }
  int feature_count() const;  // 2C + dof + 3 by default
  int head_outputs() const;   // outputs of the last dense layer
  bool trajectory_head() const { return head == HeadType::kNdp || head == HeadType::kVanilla; }

  // Empty when usable, else a one-line explanation naming the field.
  std::string Validate() const;
};

// The paper's net for a robot and DMP: `height` x `width` x `channels` images,
// T = points, N = n_basis, scales 1 rad for goals and weight_scale for weights.
NetworkSpec DefaultNetworkSpec(const RobotModel& robot, int height, int width, int channels,
                               int points, int n_basis, float weight_scale = 50.0f);

void to_json(nlohmann::json& j, const NetworkSpec& s);
// Throws std::invalid_argument naming the offending field.
void from_json(const nlohmann::json& j, NetworkSpec& s);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_NETWORK_SPEC_H_
