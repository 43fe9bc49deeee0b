// Runs a loaded Model: one image + the measured joint state in, a checked
// joint trajectory out.
//
//   auto model = std::make_shared<hndp::Model>();
//   hndp::Model::Load("scoop.hndp", model.get());           // check the Status
//   std::unique_ptr<hndp::Policy> policy;
//   hndp::Policy::Create(model, &policy);                    // allocates the arena
//   hndp::TrajectoryView traj;
//   hndp::Status s = policy->Infer(image, state, &traj);     // real-time safe
//
// Infer: resize (bilinear, half-pixel) the camera image from its native size
// to the network input and normalise, run the CNN trunk, spatial softmax,
// append the joint positions and the tool position (forward kinematics of the
// model's robot), dense layers, head (NDP: DMP rollout via the precomputed
// response map; vanilla: fixed time basis), then the safety check (safety.h).
// InferState (state-input models, the RL policies): normalise the observation,
// dense/tanh layers, NDP head from the joint state read out of the
// observation, then the plan-chunk safety check (docs/RUNTIME.md).
// No heap allocation, no exceptions, no locks, no I/O. The returned view
// points into the Policy's arena and is valid until the next Infer.
// A Policy is not thread-safe; use one per thread (they may share the Model).
// C++17.
#ifndef HNDP_POLICY_H_
#define HNDP_POLICY_H_

#include <cstddef>
#include <cstdint>
#include <memory>

#include "hndp/model.h"
#include "hndp/safety.h"
#include "hndp/status.h"
#include "hndp/trajectory.h"

namespace hndp {

// An 8-bit camera image: gray (1 channel) or RGB (3 channels, R first), rows
// row_bytes apart (0 means tightly packed: width * channels).
struct ImageView {
  const uint8_t* data = nullptr;
  int width = 0, height = 0, channels = 0;
  size_t row_bytes = 0;
};

// Measured joint state, dof values each (the model's joint order).
struct JointState {
  const double* position = nullptr;  // [rad]
  const double* velocity = nullptr;  // [rad/s]; null = at rest
  int dof = 0;
};

// One observation for a state-input model (Model::input_kind() == kState):
// Model::state_input().size values in the order the policy was trained on.
struct StateView {
  const double* values = nullptr;
  int size = 0;
};

struct PolicyOptions {
  // Use the portable reference kernels instead of the fastest ones for this CPU
  // (slow; for checking the fast kernels).
  bool reference_kernels = false;
  // Run the safety check inside Infer (a failed check returns kUnsafeTrajectory).
  bool check_safety = true;
  SafetyOptions safety;  // Infer: a whole motion from rest to rest
  // InferState: one plan chunk of a continuing motion (PlanChunkSafetyOptions).
  SafetyOptions plan_safety = PlanChunkSafetyOptions();
};

class Policy {
 public:
  static Status Create(std::shared_ptr<const Model> model, std::unique_ptr<Policy>* out,
                       const PolicyOptions& options = {});
  ~Policy();
  Policy(const Policy&) = delete;
  Policy& operator=(const Policy&) = delete;

  // On kUnsafeTrajectory *trajectory is still filled (for inspection and
  // plots), but it must not be streamed; safety_report() says why.
  Status Infer(const ImageView& image, const JointState& state,
               TrajectoryView* trajectory) noexcept;

  // State-input models: the next plan (head().points points, positions,
  // velocities and accelerations) from one observation. The plan starts at
  // the joint positions and velocities inside the observation (the model's
  // state_input offsets). On kUnsafeTrajectory *plan is filled, not to be sent.
  // kInputKindMismatch on an image model (and Infer on a state model).
  Status InferState(const StateView& state, TrajectoryView* plan) noexcept;

  const Model& model() const noexcept { return *model_; }
  const SafetyReport& safety_report() const noexcept { return report_; }
  const PolicyOptions& options() const noexcept { return options_; }
  const char* kernel_name() const noexcept;  // "avx512", "avx2", "portable", "reference"

  // Intermediate values of the last Infer (for tests against the trainer):
  // the feature vector after the robot-state concat (InferState: the
  // normalised observation), the last layer's output
  // (raw head outputs), and for NDP heads the DMP goal [dof] and weights [dof][N].
  const float* features() const noexcept { return features_; }
  int feature_count() const noexcept { return feature_count_; }
  const float* head_output() const noexcept { return head_output_; }
  const float* dmp_goal() const noexcept { return dmp_goal_; }
  const float* dmp_weights() const noexcept { return dmp_weights_; }

 private:
  Policy();
  struct State;  // arena, kernels, DMP response map (runtime/src/policy/policy.cpp)

  std::shared_ptr<const Model> model_;
  PolicyOptions options_;
  SafetyReport report_;
  std::unique_ptr<State> state_;
  const float* features_ = nullptr;
  int feature_count_ = 0;
  const float* head_output_ = nullptr;
  const float* dmp_goal_ = nullptr;
  const float* dmp_weights_ = nullptr;
};

}  // namespace hndp

#endif  // HNDP_POLICY_H_
