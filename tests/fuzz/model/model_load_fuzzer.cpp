// libFuzzer target: Model::LoadBytes on arbitrary bytes must return a Status,
// never crash, leak or read out of bounds (built with ASan/UBSan). When a
// mutated input does load, one Infer (InferState for a state-input model)
// runs on it as well, so that whatever the loader accepts is also safe to
// execute.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "hndp/model.h"
#include "hndp/policy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hndp::LoadOptions options;
  options.max_arena_bytes = size_t(64) << 20;  // keep each run small and fast
  auto model = std::make_shared<hndp::Model>();
  const hndp::Status s = hndp::Model::LoadBytes(data, size, model.get(), options);
  if (!s.ok()) return 0;
  // The loader accepted it: bound the work, then run it once.
  if (model->total_macs() > 5e7) return 0;
  std::unique_ptr<hndp::Policy> policy;
  if (!hndp::Policy::Create(model, &policy).ok()) return 0;
  hndp::TrajectoryView t;
  if (model->input_kind() == hndp::InputKind::kState) {
    // An observation at the normaliser's mean, joints mid-range and at rest.
    const hndp::StateInputInfo& in = model->state_input();
    std::vector<double> s(in.mean, in.mean + in.size);
    for (int d = 0; d < model->dof(); ++d) {
      s[size_t(in.joint_position_offset + d)] =
          0.5 * (model->robot().limits[d].q_min + model->robot().limits[d].q_max);
      s[size_t(in.joint_velocity_offset + d)] = 0;
    }
    (void)policy->InferState(hndp::StateView{s.data(), in.size}, &t);
    return 0;
  }
  const hndp::ImageSpec& im = model->image();
  const int w = im.max_input_width < 64 ? im.max_input_width : 64;
  const int h = im.max_input_height < 64 ? im.max_input_height : 64;
  std::vector<uint8_t> pixels(size_t(w) * h * im.channels, 128);
  std::vector<double> q(size_t(model->dof()), 0.0);
  for (int d = 0; d < model->dof(); ++d)
    q[size_t(d)] = 0.5 * (model->robot().limits[d].q_min + model->robot().limits[d].q_max);
  (void)policy->Infer(hndp::ImageView{pixels.data(), w, h, im.channels, 0},
                      hndp::JointState{q.data(), nullptr, model->dof()}, &t);
  return 0;
}
