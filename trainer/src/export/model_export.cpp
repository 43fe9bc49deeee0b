#include "hndp/trainer/export/model_export.h"

#include <ctime>
#include <stdexcept>
#include <string>

#include "hndp/io/error.h"
#include "hndp/trainer/nn/vanilla_head.h"
#include "hndp/trainer/utc_time.h"
#include "hndp/version.h"

namespace hndp::trainer {

namespace {

std::vector<float> Slice(const std::vector<float>& p, int offset, int count) {
  return std::vector<float>(p.begin() + offset, p.begin() + offset + count);
}

}  // namespace

ModelSpec ToModelSpec(const nn::Network<float>& net, const ExportInfo& info) {
  const nn::NetworkSpec& s = net.spec();
  if (!s.trajectory_head())
    throw std::invalid_argument(std::string("export: a network with the pretraining head '") +
                                nn::HeadTypeName(s.head) +
                                "' cannot run on the robot; give it an ndp or vanilla head");
  const int dof = s.dof();
  if (!info.joint_names.empty() && int(info.joint_names.size()) != dof)
    throw std::invalid_argument("export: " + std::to_string(info.joint_names.size()) +
                                " joint names for a " + std::to_string(dof) + "-joint robot");
  const std::vector<float>& p = net.parameters();
  ModelSpec m;
  m.name = info.name;
  m.task = info.task;
  m.dataset_id = info.dataset_id;
  m.seed = info.seed;
  m.trainer_version = std::string("hndp trainer ") + HNDP_VERSION_STRING;
  m.created_utc = info.created_utc.empty() ? UtcNow() : info.created_utc;

  ImageSpec& im = m.image;
  im.width = s.image_width;
  im.height = s.image_height;
  im.channels = s.image_channels;
  im.format = s.image_channels == 1 ? PixelFormat::kGray8 : PixelFormat::kRgb8;
  for (int c = 0; c < 3; ++c) {
    im.mean[c] = s.mean[c];
    im.std[c] = s.std[c];
  }
  im.max_input_width = info.max_input_width;
  im.max_input_height = info.max_input_height;

  for (size_t i = 0; i < s.convs.size(); ++i) {
    const nn::Conv2dShape& cs = net.conv(int(i)).shape();
    const std::string n = std::to_string(i + 1);
    LayerSpec conv = LayerSpec::Conv("conv" + n, cs.in_c, cs.out_c, cs.kernel, cs.stride, cs.pad);
    conv.weights = Slice(p, net.conv_offset(int(i)), cs.weight_count());
    conv.bias = Slice(p, net.conv_offset(int(i)) + cs.weight_count(), cs.out_c);
    m.layers.push_back(std::move(conv));
    m.layers.push_back(LayerSpec::Relu("relu" + n));
  }
  m.layers.push_back(LayerSpec::SpatialSoftmax("spatial_softmax", p[net.temperature_offset()]));
  LayerSpec state = LayerSpec::RobotState("robot_state");
  state.joint_positions = s.joint_positions;
  state.tool_position = s.tool_position;
  m.layers.push_back(state);
  for (int i = 0; i < net.dense_count(); ++i) {
    const nn::Dense<float>& d = net.dense(i);
    const bool head = i + 1 == net.dense_count();
    const std::string name = head ? "head" : "fc" + std::to_string(i + 1);
    LayerSpec dense = LayerSpec::Dense(name, d.in(), d.out());
    dense.weights = Slice(p, net.dense_offset(i), d.in() * d.out());
    dense.bias = Slice(p, net.dense_offset(i) + d.in() * d.out(), d.out());
    m.layers.push_back(std::move(dense));
    if (!head) m.layers.push_back(LayerSpec::Relu(name + "_relu"));
  }

  HeadSpec& h = m.head;
  h.points = s.dmp.points;
  h.control_period = s.control_period;
  if (s.head == nn::HeadType::kNdp) {
    h.kind = HeadKind::kNdp;
    h.n_basis = s.dmp.n_basis;
    h.a_x = s.dmp.a_x;
    h.a_z = s.dmp.a_z;
    h.tau = s.dmp.tau;
    h.substeps = s.dmp.substeps_per_point;
    h.forcing_scaled = s.dmp.forcing == ForcingMode::kScaled;
    h.goal_scale = s.goal_scale;
    h.weight_scale = s.weight_scale;
  } else {
    h.kind = HeadKind::kVanilla;
    h.basis_size = s.vanilla_knots > 0 ? s.vanilla_knots : s.dmp.points;
    h.basis = nn::HatTimeBasis(s.dmp.points, h.basis_size);
    h.traj_scale = s.traj_scale;
  }

  m.robot.name = info.robot_name;
  m.robot.model = s.robot;
  m.robot.joint_names = info.joint_names;
  if (m.robot.joint_names.empty())
    for (int d = 0; d < dof; ++d) m.robot.joint_names.push_back("j" + std::to_string(d + 1));
  return m;
}

void ExportModel(const nn::Network<float>& network, const ExportInfo& info,
                 const std::string& path) {
  const Status st = WriteModelFile(ToModelSpec(network, info), path);
  if (!st.ok()) throw hndp::Error("export " + path + ": " + st.message());
}

}  // namespace hndp::trainer
