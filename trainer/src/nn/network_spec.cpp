#include "hndp/trainer/nn/network_spec.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

using nlohmann::json;

const char* HeadTypeName(HeadType h) {
  switch (h) {
    case HeadType::kNdp:
      return "ndp";
    case HeadType::kVanilla:
      return "vanilla";
    case HeadType::kObjectPosition:
      return "object_position";
    case HeadType::kDigitClass:
      return "digit_class";
  }
  return "?";
}

namespace {

HeadType ParseHead(const std::string& s) {
  for (HeadType h :
       {HeadType::kNdp, HeadType::kVanilla, HeadType::kObjectPosition, HeadType::kDigitClass})
    if (s == HeadTypeName(h)) return h;
  throw std::invalid_argument("network spec: head '" + s +
                              "' is not one of ndp, vanilla, object_position, digit_class");
}

json PoseJson(const Pose& p) {
  return json{{"rotation", std::vector<double>(p.rotation, p.rotation + 9)},
              {"position", std::vector<double>(p.position, p.position + 3)}};
}

void PoseFrom(const json& j, const char* what, Pose& p) {
  const auto r = j.at("rotation").get<std::vector<double>>();
  const auto t = j.at("position").get<std::vector<double>>();
  if (r.size() != 9 || t.size() != 3)
    throw std::invalid_argument(std::string("network spec: robot.") + what +
                                " needs rotation[9] and position[3]");
  for (int i = 0; i < 9; ++i) p.rotation[i] = r[i];
  for (int i = 0; i < 3; ++i) p.position[i] = t[i];
}

}  // namespace

int NetworkSpec::feature_count() const {
  const int keypoints = convs.empty() ? 0 : 2 * convs.back().out_channels;
  return keypoints + (joint_positions ? dof() : 0) + (tool_position ? 3 : 0);
}

int NetworkSpec::head_outputs() const {
  switch (head) {
    case HeadType::kNdp:
      return dmp.dof * (dmp.n_basis + 1);
    case HeadType::kVanilla:
      return (vanilla_knots > 0 ? vanilla_knots : dmp.points) * dmp.dof;
    case HeadType::kObjectPosition:
      return 3;
    case HeadType::kDigitClass:
      return classes;
  }
  return 0;
}

std::string NetworkSpec::Validate() const {
  if (image_height <= 0 || image_width <= 0 || (image_channels != 1 && image_channels != 3))
    return "image: need positive height/width and 1 or 3 channels";
  for (int c = 0; c < image_channels; ++c)
    if (!(std[c] > 0)) return "image: std[" + std::to_string(c) + "] must be > 0";
  if (convs.empty()) return "convs: need at least one conv layer";
  int h = image_height, w = image_width;
  for (size_t i = 0; i < convs.size(); ++i) {
    const ConvLayerSpec& c = convs[i];
    if (c.out_channels <= 0 || c.kernel <= 0 || c.stride <= 0 || c.pad < 0)
      return "convs[" + std::to_string(i) + "]: need positive channels/kernel/stride, pad >= 0";
    h = (h + 2 * c.pad - c.kernel) / c.stride + 1;
    w = (w + 2 * c.pad - c.kernel) / c.stride + 1;
    if (h <= 0 || w <= 0) return "convs[" + std::to_string(i) + "]: output would be empty";
  }
  if (!(initial_temperature > 0)) return "initial_temperature must be > 0";
  if (robot.dof < 1 || robot.dof > kMaxJoints)
    return "robot.dof must be in [1, " + std::to_string(kMaxJoints) + "]";
  for (size_t i = 0; i < hidden.size(); ++i)
    if (hidden[i] <= 0) return "hidden[" + std::to_string(i) + "] must be > 0";
  if (trajectory_head()) {
    if (dmp.dof != robot.dof) return "dmp.dof must equal robot.dof";
    if (dmp.points <= 0) return "dmp.points must be > 0";
    if (!(control_period > 0)) return "control_period must be > 0";
  }
  const size_t dof = static_cast<size_t>(robot.dof);
  if (head == HeadType::kNdp) {
    if (const char* e = DmpSettingsError(dmp)) return std::string("dmp: ") + e;
    if (goal_scale.size() != dof || weight_scale.size() != dof)
      return "goal_scale and weight_scale need one value per joint";
  }
  if (head == HeadType::kVanilla) {
    if (vanilla_knots < 0 || vanilla_knots > dmp.points)
      return "vanilla_knots must be in [0, dmp.points]";
    if (traj_scale.size() != dof) return "traj_scale needs one value per joint";
  }
  if (head == HeadType::kDigitClass && classes < 2) return "classes must be >= 2";
  return "";
}

NetworkSpec DefaultNetworkSpec(const RobotModel& robot, int height, int width, int channels,
                               int points, int n_basis, float weight_scale) {
  NetworkSpec s;
  s.image_height = height;
  s.image_width = width;
  s.image_channels = channels;
  s.robot = robot;
  s.dmp.dof = robot.dof;
  s.dmp.n_basis = n_basis;
  s.dmp.points = points;
  s.goal_scale.assign(robot.dof, 1.0f);
  s.weight_scale.assign(robot.dof, weight_scale);
  s.traj_scale.assign(robot.dof, 1.0f);
  return s;
}

void to_json(json& j, const NetworkSpec& s) {
  json convs = json::array();
  for (const auto& c : s.convs)
    convs.push_back({{"out_channels", c.out_channels},
                     {"kernel", c.kernel},
                     {"stride", c.stride},
                     {"pad", c.pad}});
  json links = json::array();
  for (int i = 0; i < s.robot.dof; ++i) {
    const DhLink& l = s.robot.links[i];
    const JointLimits& m = s.robot.limits[i];
    links.push_back({{"a", l.a},
                     {"d", l.d},
                     {"alpha", l.alpha},
                     {"theta_offset", l.theta_offset},
                     {"q_min", m.q_min},
                     {"q_max", m.q_max},
                     {"v_max", m.v_max},
                     {"a_max", m.a_max},
                     {"j_max", m.j_max}});
  }
  j = json{
      {"image",
       {{"height", s.image_height},
        {"width", s.image_width},
        {"channels", s.image_channels},
        {"mean", s.mean},
        {"std", s.std}}},
      {"convs", convs},
      {"initial_temperature", s.initial_temperature},
      {"joint_positions", s.joint_positions},
      {"tool_position", s.tool_position},
      {"robot",
       {{"links", links}, {"flange", PoseJson(s.robot.flange)}, {"tool", PoseJson(s.robot.tool)}}},
      {"hidden", s.hidden},
      {"head", HeadTypeName(s.head)},
      {"dmp",
       {{"dof", s.dmp.dof},
        {"n_basis", s.dmp.n_basis},
        {"points", s.dmp.points},
        {"substeps_per_point", s.dmp.substeps_per_point},
        {"a_x", s.dmp.a_x},
        {"a_z", s.dmp.a_z},
        {"tau", s.dmp.tau},
        {"forcing", s.dmp.forcing == ForcingMode::kScaled ? "scaled" : "unscaled"}}},
      {"control_period", s.control_period},
      {"goal_scale", s.goal_scale},
      {"weight_scale", s.weight_scale},
      {"vanilla_knots", s.vanilla_knots},
      {"traj_scale", s.traj_scale},
      {"classes", s.classes}};
}

void from_json(const json& j, NetworkSpec& s) {
  std::string field;
  try {
    s = NetworkSpec{};
    field = "image";
    const json& im = j.at("image");
    s.image_height = im.at("height").get<int>();
    s.image_width = im.at("width").get<int>();
    s.image_channels = im.at("channels").get<int>();
    s.mean = im.at("mean").get<std::array<float, 3>>();
    s.std = im.at("std").get<std::array<float, 3>>();
    field = "convs";
    s.convs.clear();
    for (const json& c : j.at("convs"))
      s.convs.push_back({c.at("out_channels").get<int>(), c.at("kernel").get<int>(),
                         c.at("stride").get<int>(), c.at("pad").get<int>()});
    field = "initial_temperature";
    s.initial_temperature = j.at(field).get<float>();
    field = "joint_positions";
    s.joint_positions = j.at(field).get<bool>();
    field = "tool_position";
    s.tool_position = j.at(field).get<bool>();
    field = "robot";
    const json& links = j.at("robot").at("links");
    if (links.size() < 1 || links.size() > static_cast<size_t>(kMaxJoints))
      throw std::invalid_argument("network spec: robot.links needs 1.." +
                                  std::to_string(kMaxJoints) + " entries");
    s.robot = RobotModel{};
    s.robot.dof = static_cast<int>(links.size());
    for (int i = 0; i < s.robot.dof; ++i) {
      const json& l = links[i];
      s.robot.links[i] = {l.at("a").get<double>(), l.at("d").get<double>(),
                          l.at("alpha").get<double>(), l.at("theta_offset").get<double>()};
      s.robot.limits[i] = {l.at("q_min").get<double>(), l.at("q_max").get<double>(),
                           l.at("v_max").get<double>(), l.at("a_max").get<double>(),
                           l.at("j_max").get<double>()};
    }
    PoseFrom(j.at("robot").at("flange"), "flange", s.robot.flange);
    PoseFrom(j.at("robot").at("tool"), "tool", s.robot.tool);
    field = "hidden";
    s.hidden = j.at(field).get<std::vector<int>>();
    field = "head";
    s.head = ParseHead(j.at(field).get<std::string>());
    field = "dmp";
    const json& d = j.at("dmp");
    s.dmp.dof = d.at("dof").get<int>();
    s.dmp.n_basis = d.at("n_basis").get<int>();
    s.dmp.points = d.at("points").get<int>();
    s.dmp.substeps_per_point = d.at("substeps_per_point").get<int>();
    s.dmp.a_x = d.at("a_x").get<double>();
    s.dmp.a_z = d.at("a_z").get<double>();
    s.dmp.tau = d.at("tau").get<double>();
    const std::string forcing = d.at("forcing").get<std::string>();
    if (forcing != "scaled" && forcing != "unscaled")
      throw std::invalid_argument("network spec: dmp.forcing '" + forcing +
                                  "' is not 'scaled' or 'unscaled'");
    s.dmp.forcing = forcing == "scaled" ? ForcingMode::kScaled : ForcingMode::kUnscaled;
    for (const char* f : {"control_period", "goal_scale", "weight_scale", "vanilla_knots",
                          "traj_scale", "classes"}) {
      field = f;
      (void)j.at(field);
    }
    s.control_period = j.at("control_period").get<double>();
    s.goal_scale = j.at("goal_scale").get<std::vector<float>>();
    s.weight_scale = j.at("weight_scale").get<std::vector<float>>();
    s.vanilla_knots = j.at("vanilla_knots").get<int>();
    s.traj_scale = j.at("traj_scale").get<std::vector<float>>();
    s.classes = j.at("classes").get<int>();
  } catch (const json::exception& e) {
    throw std::invalid_argument("network spec: field '" + field + "': " + e.what());
  }
  const std::string err = s.Validate();
  if (!err.empty()) throw std::invalid_argument("network spec: " + err);
}

}  // namespace hndp::trainer::nn
