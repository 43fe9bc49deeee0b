// The simulated-task interface shared by the trainer's simulated H-NDP driver,
// `hndp sim dataset` and `hndp eval` (docs/TASKS.md).
//
// A task (writing, scooping, pouring) is a Panda with a tool, a fixed set of
// regions split into train and held-out test, and four operations:
//
//   Scene s   = task.SampleScene(Split::kTest, region, round, seed);  // what is on the table
//   JointTrajectory demo = task.ExpertDemo(s);                        // what a demonstrator does
//   cv::Mat img = task.RenderObservation(s);                          // what the camera sees
//   Verdict v = task.Judge(s, executed);                              // did it work, and why not
//
// Conventions (shared with the runtime, docs/TASKS.md "Conventions"): rad, m, s, Panda joint
// order j1..j7, base frame z up with the table plane at z = 0. A trajectory
// holds kDemoPoints points at kControlPeriod; point k is the commanded state
// at time (k+1)*period — the start state (scene.start_q, at t = 0) is NOT
// part of it, exactly like the DMP rollout and hndp::TrajectoryView.
//
// Everything is deterministic: the same (split, region, round, seed) gives the
// same scene, the same pixels and the same demo on every machine.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/robot.h"

namespace hndp::trainer {

inline constexpr double kControlPeriod = 0.02;  // [s] 50 Hz, as in the paper
inline constexpr int kDemoPoints = 350;         // points per trajectory (7 s)

enum class Split { kTrain, kTest };
const char* SplitName(Split split);  // "train" | "test"
// "train" | "test" → Split; nothing for any other text.
std::optional<Split> FindSplit(std::string_view text);
// "split 'x' is not one of: train, test" (what a caller says when FindSplit finds nothing).
std::string UnknownSplitMessage(std::string_view text);

// A joint-space trajectory owned by the trainer. Row-major [point][joint].
struct JointTrajectory {
  int dof = 0;
  double period = kControlPeriod;  // [s]
  std::vector<double> q;           // points*dof; point k at time (k+1)*period

  int points() const { return dof > 0 ? static_cast<int>(q.size()) / dof : 0; }
  const double* point(int k) const { return q.data() + static_cast<size_t>(k) * dof; }
  double* point(int k) { return q.data() + static_cast<size_t>(k) * dof; }
};

// A rigid object standing on the table (bowl, target cup) or the writing
// board: position of its reference point in the base frame and yaw about z.
struct ObjectPose {
  double x = 0, y = 0, z = 0;  // [m]
  double yaw = 0;              // [rad]
};

// Per-observation nuisance, drawn from the seed (the paper moved the camera
// and objects a little on purpose). All zero = the nominal scene.
struct Perturbation {
  double camera_shift[3] = {0, 0, 0};   // [m], each within ±0.01
  double camera_rotate[3] = {0, 0, 0};  // [rad] roll/pitch/yaw, each within ±1°
  double light_gain = 1.0;              // multiplies shading
  double light_bias = 0.0;              // added to pixel values [0..255 scale]
  double light_azimuth = 0.0;           // [rad] direction of the key light
  double noise_sigma = 0.0;             // pixel noise std [0..255 scale]
  double object_shift[2] = {0, 0};      // [m] x/y jitter applied to `object`
};

// One regions's location, e.g. a bowl position, or a digit for writing.
struct Region {
  int id = 0;         // index within its split, 0-based
  std::string name;   // "train-03", "test-07", "digit-4", ...
  ObjectPose object;  // nominal object pose (writing: board pose)
  int label = -1;     // writing: the digit 0..9; -1 otherwise
};

struct Scene {
  std::string task;  // "scoop" | "pour" | "write"
  Split split = Split::kTrain;
  int region = 0;  // Region::id
  int round = 0;   // refinement round the observation belongs to
  uint64_t seed = 0;
  ObjectPose object;                                // the actual object pose (nominal + jitter)
  Perturbation perturbation;                        // what RenderObservation applies
  std::array<double, 7> start_q;                    // robot state at t = 0 (the Panda home pose)
  int label = -1;                                   // writing: the digit to write; -1 otherwise
  nlohmann::json extra = nlohmann::json::object();  // task-specific, stored in dataset.json
};

// The outcome of one execution. `reasons` says, in words a person checks
// against a video, why it failed ("tip never below 3 cm above the bowl
// bottom (lowest 6.1 cm)"); on success it may hold notes. `metrics` are the
// numbers behind the verdict, for plots and reports.
struct Verdict {
  bool success = false;
  std::vector<std::string> reasons;
  std::vector<std::pair<std::string, double>> metrics;
};

// Width/height/channels of the observation image (and of the model input).
struct ImageSpec {
  int width = 0, height = 0;
  int channels = 0;  // 3 = RGB (cv::Mat CV_8UC3 in R,G,B order), 1 = gray (CV_8UC1)
};

class Task {
 public:
  virtual ~Task() = default;

  virtual std::string Name() const = 0;  // "scoop" | "pour" | "write"
  // The Panda with this task's tool centre point (spoon tip, cup lip, pen tip).
  virtual const RobotModel& Robot() const = 0;
  // Every built-in task runs on the simulated Panda (holding its tool).
  virtual std::string RobotName() const { return kPandaRobotName; }
  virtual ImageSpec Image() const = 0;

  virtual int RegionCount(Split split) const = 0;
  // Throws std::out_of_range for an index outside [0, RegionCount(split)).
  virtual Region GetRegion(Split split, int index) const = 0;

  // A scene of region `index`: nominal object pose + jitter and rendering
  // perturbations drawn from (split, index, round, seed).
  virtual Scene SampleScene(Split split, int index, int round, uint64_t seed) const = 0;
  // The region with no perturbation at all (what the demonstrator was shown).
  virtual Scene NominalScene(Split split, int index) const = 0;

  // The expert's joint trajectory for the scene as given (it plans for
  // scene.object): kDemoPoints points, starts and ends at rest, within every
  // Panda limit. Throws std::runtime_error if the expert cannot plan it.
  virtual JointTrajectory ExpertDemo(const Scene& scene) const = 0;

  // What the webcam sees before the motion: the scene with the arm at
  // scene.start_q, perturbed by scene.perturbation. Size per Image().
  virtual cv::Mat RenderObservation(const Scene& scene) const = 0;

  // Executes `executed` (the commanded joints, starting from scene.start_q)
  // in the scene and judges it. Never throws for bad trajectories: wrong
  // size, NaN or limit violations are failures with a reason. The metric
  // "rate_limits_ok" (1/0) says whether velocity, acceleration, jerk and rest
  // were inside the limits.
  virtual Verdict Judge(const Scene& scene, const JointTrajectory& executed) const = 0;

  // Diagnostic only (`hndp eval --ignore-rate-limits`): off, Judge no longer
  // fails a trajectory for its velocity, acceleration, jerk or rest, only
  // for its path (shape, NaN, positions) and the task. It tells whether a
  // shaky policy had the right motion; the runtime and the bridge refuse
  // such trajectories whatever this says. On by default.
  void SetRateLimitCheck(bool on) { check_rate_limits_ = on; }
  bool RateLimitCheck() const { return check_rate_limits_; }

  // A scene for the trunk's pretraining made from `scene`: by default the
  // object moved to (x, y) on the table (the trunk learns where it is); a
  // task whose regions carry digit labels (writing) keeps the board and
  // shows the digit in one of the pretraining writers' hands, from `seed`.
  virtual Scene PretrainingScene(Scene scene, double x, double y, uint64_t seed) const {
    (void)seed;
    scene.object.x = x, scene.object.y = y;
    return scene;
  }

  // Writing: `scene` showing a real handwritten digit of its label (the
  // MNIST digits tools/bootstrap caches, docs/WRITING.md): one of the
  // training part picked by `seed`, or with `held_out` the seed-th held-out
  // one, which no training reads. Other tasks keep the default, which throws
  // std::invalid_argument.
  virtual Scene RealDigitScene(Scene scene, uint64_t seed, bool held_out) const {
    (void)scene, (void)seed, (void)held_out;
    throw std::invalid_argument(Name() + ": real digits belong to a task whose label is a digit");
  }

  // A picture of what the execution did, for eval plots: scoop/pour draw the
  // tool path over the scene image, writing draws the digit beside the input.
  virtual cv::Mat RenderOutcome(const Scene& scene, const JointTrajectory& executed) const = 0;

  // A test scene whose observation is an outside image file, judged against
  // `label`: a photo of a digit for the writing task. Tasks whose success
  // does not follow from a label (where is the bowl?) keep the default, which
  // throws std::invalid_argument. RenderObservation then reads the file and
  // throws std::runtime_error naming it if it cannot.
  virtual Scene SceneFromImage(const std::string& image_file, int label) const {
    (void)image_file, (void)label;
    throw std::invalid_argument(Name() + ": scenes from outside images need a task whose " +
                                "label is in the image (write)");
  }

  // Task description stored in dataset.json ("task" object): geometry, tool,
  // success thresholds. Must be JSON-serialisable and deterministic.
  virtual nlohmann::json Metadata() const = 0;

 protected:
  bool check_rate_limits_ = true;
};

// "scoop" | "pour" | "write" → a new task. A name no task registered is a
// bug of the caller (user text is looked up with HasTask first): throws
// std::invalid_argument with UnknownTaskMessage.
std::unique_ptr<Task> MakeTask(std::string_view name);
std::vector<std::string> TaskNames();  // sorted
bool HasTask(std::string_view name);   // MakeTask(name) would make one
// "unknown task 'x' (known: pour, scoop, write)", the names from the registry.
std::string UnknownTaskMessage(std::string_view name);

// What a task trains with unless the config says otherwise (docs/HNDP.md,
// "Per-task defaults"): config fields, by their names in the config JSON,
// that the task sets on top of the budget preset `budget` ("tiny", "small",
// "paper"); the config's own fields still win. {} = the preset as it is.
using TrainingDefaultsFn = nlohmann::json (*)(const std::string& budget);

// A task's entry in the registry.
struct TaskRegistration {
  const char* name;                      // "scoop", ...
  std::unique_ptr<Task> (*make)();       // a new task
  TrainingDefaultsFn training_defaults;  // may be null: the presets as they are
  bool digit_labels = false;             // its regions' labels are digits (writing)
};

// Every task registers itself from its own trainer/src/tasks/<name>_task.cpp,
// like the CLI's command groups, so adding a task touches no other file:
//
//   HNDP_REGISTER_TASK(scoop, {"scoop", [] { ... }, nullptr});
//
// (trainer/src/tasks/module.cmake keeps each registering file in a static
// link: the linker is told the symbol hndp_task_<name>.)
struct TaskRegistrar {
  explicit TaskRegistrar(const TaskRegistration& task);
};
#define HNDP_REGISTER_TASK(id, ...) \
  extern "C" const ::hndp::trainer::TaskRegistrar hndp_task_##id { __VA_ARGS__ }

// The config fields task `name` sets in preset `budget` (TrainingDefaultsFn)
// for a run whose labels are digits or not (`digit_labels`). The labels
// decide when they disagree with the name (a dataset's): digit labels get
// the defaults of the task whose labels are digits (writing) whatever the
// dataset's task is called, and a "write" dataset without them gets {}.
nlohmann::json TaskTrainingDefaults(const std::string& name, bool digit_labels,
                                    const std::string& budget);

}  // namespace hndp::trainer
