// The starting point of a run (training_inputs.h): the local experts' demos,
// round-0 observations and the pretraining stream, from a built-in task or
// a dataset folder.
#include "hndp/trainer/driver/training_inputs.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "hndp/trainer/writing/digit_photo.h"
#include "hndp/trainer/writing/mnist_digits.h"

#include "driver/driver_steps.h"
#include "driver/observation_rounds.h"

namespace hndp::trainer::driver {

namespace {

// Writing's real digits: the cached MNIST and/or the users' labelled images.
struct RealDigits {
  bool mnist = false;
  std::array<std::vector<std::string>, 10> files;  // by digit
};

RealDigits OpenRealDigits(const TrainConfig& c) {
  RealDigits r;
  try {
    for (const std::string& e : c.pretrain_digits) {
      if (e == "mnist") {
        r.mnist = true;
        writing::CachedMnistDigits();  // a missing cache fails now, not mid-run
        continue;
      }
      for (const writing::DigitImageFile& f : writing::ListDigitImages(e))
        r.files[size_t(f.digit)].push_back(f.path);
    }
  } catch (const std::runtime_error& e) {
    throw ConfigError(std::string("pretrain digits: ") + e.what());
  }
  for (int d = 0; d < 10 && !r.mnist; ++d)
    if (r.files[size_t(d)].empty())
      throw ConfigError("pretrain digits: no image of digit " + std::to_string(d) +
                        " in the folders given (every digit needs one, or add mnist)");
  return r;
}

// Makes the pretraining observation `o` (its label and seed set) a real digit
// for a share `real_digits` of seeds; the others stay the generator's.
void ChooseDigitSource(const RealDigits& r, double real_digits, Observation* o) {
  const uint64_t pick = Mix(o->seed, 0xD1617);
  if (double(pick >> 11) * 0x1.0p-53 >= real_digits) return;
  const std::vector<std::string>& files = r.files[size_t(o->label)];
  const uint64_t which = Mix(pick, 1);
  if (files.empty() || (r.mnist && which % 2 == 0)) {
    o->round = kRealDigitRound;
  } else {
    o->round = kUserDigitRound;
    o->image = files[(which >> 1) % files.size()];
  }
}

}  // namespace

bool WritesDigits(const Task& task) { return task.GetRegion(Split::kTrain, 0).label >= 0; }

TrainingInputs InputsFromTask(const Task& task, const TrainConfig& given, uint64_t seed) {
  TrainingInputs in;
  TrainingState& s = in.state;
  // Digit-labelled regions (writing): writing presets, digit pretraining.
  const bool digits = WritesDigits(task);
  s.config = ConfigForTask(given, {task.Name(), digits});
  const TrainConfig& config = s.config;
  const RealDigits real = digits ? OpenRealDigits(config) : RealDigits{};
  s.seed = seed;
  s.task = task.Name();
  s.points = kDemoPoints;
  s.alpha = EffectiveAlpha(config);
  in.robot = task.Robot();
  in.robot_name = task.RobotName();
  const ImageSpec im = task.Image();
  in.native_width = im.width, in.native_height = im.height, in.channels = im.channels;
  const int dof = in.robot.dof;
  for (int j = 0; j < dof; ++j) s.joint_names.push_back("j" + std::to_string(j + 1));
  const int m = RegionsToTrain(config, task.RegionCount(Split::kTrain), task.Name());
  const int d = config.demos_per_region;
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  // An observation of region i in the scene (round, seed), learning `expert`.
  auto observe = [&](int i, int round, uint64_t obs_seed, int expert) {
    Observation o;
    o.region = i;
    o.round = round;
    o.seed = obs_seed;
    const Scene scene = task.SampleScene(Split::kTrain, i, round, obs_seed);
    o.expert = expert;
    SeeScene(scene, dof, &o);
    s.observations.push_back(std::move(o));
  };
  for (int i = 0; i < m; ++i) {
    const Region r = task.GetRegion(Split::kTrain, i);
    s.region_names.push_back(r.name);
    lo[0] = std::min(lo[0], r.object.x), hi[0] = std::max(hi[0], r.object.x);
    lo[1] = std::min(lo[1], r.object.y), hi[1] = std::max(hi[1], r.object.y);
    for (int k = 0; k < d; ++k) {
      const Scene scene = k == 0 ? task.NominalScene(Split::kTrain, i)
                                 : task.SampleScene(Split::kTrain, i, 0, Mix(seed, 0xDE30, i, k));
      const JointTrajectory demo = task.ExpertDemo(scene);
      Expert e;
      e.region = i;
      e.y0.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
      e.demo = demo.q;
      s.experts.push_back(std::move(e));
    }
    for (int k = 0; k < config.obs_per_region; ++k)
      observe(i, 0, Mix(seed, 0, i, k), i * d + k % d);
    // Writing: the digit in other people's handwriting, learning the same
    // expert (the operator's labelled digits; the paper pretrains on them).
    for (int k = 0; digits && k < config.writer_obs; ++k) {
      observe(i, kPretrainRound, Mix(seed, 0x4817, i, k), i * d);
      ChooseDigitSource(real, config.real_digits, &s.observations.back());
    }
  }
  // Pretraining scenes: the object anywhere over the training area (+3 cm),
  // like the paper's 150-250 extra locations; writing: handwritten digits.
  std::mt19937_64 rng(Mix(seed, 0x9E7));
  auto uniform = [&](double a, double b) { return a + (b - a) * double(rng() >> 11) * 0x1.0p-53; };
  // One more tenth of them, never trained on, scores the pretraining.
  const int checks = config.pretrain_scenes / 10;
  for (int k = 0; k < config.pretrain_scenes + checks; ++k) {
    Observation o;
    o.region = k % m;
    o.round = kPretrainRound;
    o.seed = Mix(seed, 0x9E7, k);
    Scene scene = task.SampleScene(Split::kTrain, o.region, o.round, o.seed);
    SeeScene(scene, dof, &o);
    if (!digits) {
      o.object[0] = uniform(lo[0] - 0.03, hi[0] + 0.03);
      o.object[1] = uniform(lo[1] - 0.03, hi[1] + 0.03);
    }
    if (digits && k < config.pretrain_scenes) ChooseDigitSource(real, config.real_digits, &o);
    // Writing scores the trunk on real digits no training reads: the held-out
    // MNIST digits (kMnistHeldOut per digit) instead of these.
    if (digits && real.mnist && k >= config.pretrain_scenes) continue;
    (k < config.pretrain_scenes ? in.pretrain : in.pretrain_check).push_back(std::move(o));
  }
  for (int k = 0; digits && real.mnist && k < m * writing::kMnistHeldOut; ++k) {
    Observation o;
    o.region = k % m;
    o.round = kHeldOutDigitRound;
    o.seed = uint64_t(k / m);  // the held-out index
    const Scene scene = task.SampleScene(Split::kTrain, o.region, o.round, o.seed);
    SeeScene(scene, dof, &o);
    in.pretrain_check.push_back(std::move(o));
  }
  return in;
}

TrainingInputs InputsFromDataset(const Dataset& ds, const TrainConfig& config, uint64_t seed) {
  TrainingInputs in;
  TrainingState& s = in.state;
  s.seed = seed;
  s.task = ds.task_name;
  s.points = ds.trajectory_points;
  s.joint_names = ds.joint_names;
  in.robot = ds.robot;
  in.robot_name = ds.robot_name;
  std::filesystem::path folder = std::filesystem::path(ds.dir).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "data/scoop/"
  in.dataset_id = folder.filename().string();
  in.native_width = ds.image.width, in.native_height = ds.image.height;
  in.channels = ds.image.channels;
  const int dof = ds.robot.dof;
  const int m = RegionsToTrain(config, int(ds.regions.size()), ds.dir);
  for (int i = 0; i < m; ++i) {
    const DatasetRegion& r = ds.regions[i];
    s.region_names.push_back(r.name);
    const JointTrajectory demo = TrajectoryFromDemo(r.demo);
    if (demo.points() != s.points)
      throw DatasetError(ds.Path(r.demo_file) + ": " + std::to_string(demo.points()) +
                         " points after the start row, dataset.json says " +
                         std::to_string(s.points));
    Expert e;
    e.region = i;
    e.y0.assign(r.demo.q.begin(), r.demo.q.begin() + dof);
    e.demo = demo.q;
    s.experts.push_back(std::move(e));
    for (const DatasetObservation& d : r.observations) {
      Observation o;
      o.expert = i;
      o.region = i;
      o.round = d.round;
      o.image = ds.Path(d.image);
      o.seed = d.seed;
      o.q = d.joint_state;
      o.has_object = d.has_object;
      o.object[0] = d.object.x, o.object[1] = d.object.y, o.object[2] = d.object.z;
      o.label = d.label;
      s.observations.push_back(o);
      if (d.has_object || d.label >= 0) in.pretrain.push_back(o);
    }
  }
  // Digit labels mean writing, whatever the dataset's task is called.
  const bool digits = WritesDigits(s);
  s.config = ConfigForTask(config, {ds.task_name, digits});
  s.config.demos_per_region = 1;
  s.alpha = EffectiveAlpha(s.config);
  return in;
}

}  // namespace hndp::trainer::driver
