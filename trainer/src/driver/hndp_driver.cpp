#include "hndp/trainer/driver/hndp_driver.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "hndp/model_builder.h"
#include "hndp/recording.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/export/model_export.h"
#include "hndp/trainer/hndp/distill.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/nn/checkpoint.h"
#include "hndp/trainer/nn/image_input.h"
#include "hndp/trainer/nn/parallel.h"
#include "hndp/trainer/writing/digit_photo.h"
#include "hndp/trainer/writing/mnist_digits.h"

#include "driver/driver_steps.h"

namespace hndp::trainer::driver {

using nlohmann::json;

namespace {

// Round of the scenes of the pretraining stream: the object anywhere over the
// training area; writing: the digit in other people's handwriting.
constexpr int kPretrainRound = 1000;
// Writing's real handwriting in that stream (TrainConfig::pretrain_digits):
// an MNIST digit of the training part picked by the seed, the seed-th
// held-out MNIST digit (pretraining's score only), a user's image file.
constexpr int kRealDigitRound = kPretrainRound + 1;
constexpr int kHeldOutDigitRound = kPretrainRound + 2;
constexpr int kUserDigitRound = kPretrainRound + 3;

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

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double Rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.empty() ? 0 : std::sqrt(s / double(a.size()));
}

DmpSettings Settings(const TrainConfig& c, int dof, int points) {
  DmpSettings s;
  s.dof = dof;
  s.n_basis = c.n_basis;
  s.points = points;
  s.forcing = c.forcing == "scaled" ? ForcingMode::kScaled : ForcingMode::kUnscaled;
  return s;
}

json ExpertToJson(const Expert& e) {
  return {{"region", e.region}, {"y0", e.y0},     {"demo", e.demo},       {"w", e.w},
          {"goal", e.goal},     {"rmse", e.rmse}, {"rollout", e.rollout}, {"a", e.a}};
}
Expert ExpertFromJson(const json& j) {
  Expert e;
  e.region = j.at("region");
  e.y0 = j.at("y0").get<std::vector<double>>();
  e.demo = j.at("demo").get<std::vector<double>>();
  e.w = j.at("w").get<std::vector<double>>();
  e.goal = j.at("goal").get<std::vector<double>>();
  e.rollout = j.at("rollout").get<std::vector<double>>();
  e.rmse = j.at("rmse");
  e.a = j.at("a");
  return e;
}

json ObservationToJson(const Observation& o) {
  return {{"expert", o.expert},
          {"round", o.round},
          {"image", o.image},
          {"region", o.region},
          {"seed", o.seed},
          {"q", o.q},
          {"has_object", o.has_object},
          {"object", {o.object[0], o.object[1], o.object[2]}},
          {"label", o.label}};
}
Observation ObservationFromJson(const json& o) {
  Observation x;
  x.expert = o.at("expert");
  x.round = o.at("round");
  x.image = o.at("image");
  x.region = o.at("region");
  x.seed = o.at("seed");
  x.q = o.at("q").get<std::vector<double>>();
  x.has_object = o.at("has_object");
  for (int i = 0; i < 3; ++i) x.object[i] = o.at("object")[i];
  x.label = o.at("label");
  return x;
}

// What a rank sends of its share (comm.h): CBOR keeps every double's bits.
std::vector<uint8_t> ToBytes(const json& j) { return json::to_cbor(j); }
json FromBytes(const std::vector<uint8_t>& b) { return json::from_cbor(b); }

}  // namespace

// --------------------------------------------------------------------------- state JSON

json StateToJson(const TrainingState& s) {
  json experts = json::array(), obs = json::array(), hist = json::array();
  for (const auto& e : s.experts) experts.push_back(ExpertToJson(e));
  for (const auto& o : s.observations) obs.push_back(ObservationToJson(o));
  for (const auto& h : s.history)
    hist.push_back({{"round", h.round},
                    {"local_rmse", h.local_rmse},
                    {"loss", h.loss},
                    {"l_bc", h.l_bc},
                    {"l_g", h.l_g},
                    {"judged", h.judged},
                    {"successes", h.successes},
                    {"local_global_rms", h.local_global_rms},
                    {"observations", h.observations},
                    {"seconds", h.seconds}});
  return {{"config", TrainConfigToJson(s.config)},
          {"seed", s.seed},
          {"task", s.task},
          {"region_names", s.region_names},
          {"joint_names", s.joint_names},
          {"points", s.points},
          {"experts", experts},
          {"observations", obs},
          {"history", hist},
          {"phase", s.phase},
          {"round", s.round},
          {"epoch", s.epoch},
          {"alpha", s.alpha}};
}

TrainingState StateFromJson(const json& j) {
  TrainingState s;
  s.config = ParseTrainConfig(j.at("config"), "checkpoint config");
  s.seed = j.at("seed");
  s.task = j.at("task");
  s.region_names = j.at("region_names").get<std::vector<std::string>>();
  s.joint_names = j.at("joint_names").get<std::vector<std::string>>();
  s.points = j.at("points");
  for (const auto& e : j.at("experts")) s.experts.push_back(ExpertFromJson(e));
  for (const auto& o : j.at("observations")) s.observations.push_back(ObservationFromJson(o));
  for (const auto& h : j.at("history")) {
    RoundSummary r;
    r.round = h.at("round");
    r.local_rmse = h.at("local_rmse");
    r.loss = h.at("loss");
    r.l_bc = h.at("l_bc");
    r.l_g = h.at("l_g");
    r.judged = h.at("judged");
    r.successes = h.at("successes");
    r.local_global_rms = h.at("local_global_rms");
    r.observations = h.at("observations");
    r.seconds = h.at("seconds");
    s.history.push_back(r);
  }
  s.phase = j.at("phase");
  s.round = j.at("round");
  s.epoch = j.at("epoch");
  s.alpha = j.at("alpha");
  return s;
}

bool WritesDigits(const TrainingState& s) {
  return std::any_of(s.observations.begin(), s.observations.end(),
                     [](const Observation& o) { return o.label >= 0; });
}

bool WritesDigits(const Task& task) { return task.GetRegion(Split::kTrain, 0).label >= 0; }

// --------------------------------------------------------------------------- images

cv::Mat SimImageSource::Load(const Observation& o) const {
  Scene scene = task_.SampleScene(Split::kTrain, o.region, o.round, o.seed);
  if (o.round == kUserDigitRound)
    return task_.RenderObservation(task_.SceneFromImage(o.image, scene.label));
  if (o.round == kRealDigitRound || o.round == kHeldOutDigitRound)
    scene = task_.RealDigitScene(scene, o.seed, o.round == kHeldOutDigitRound);
  else if (o.round >= kPretrainRound)  // the pretraining stream
    scene = task_.PretrainingScene(scene, o.object[0], o.object[1], o.seed);
  return task_.RenderObservation(scene);
}

cv::Mat FileImageSource::Load(const Observation& o) const {
  if (o.image.empty() || (sim_ && o.round == kUserDigitRound)) {
    if (!sim_) throw std::runtime_error("observation of a simulated scene but no simulated task");
    return sim_->Load(o);
  }
  cv::Mat img = ReadImageFile(o.image, cv::IMREAD_UNCHANGED);
  if (img.depth() != CV_8U) throw std::runtime_error(o.image + ": not an 8-bit image");
  cv::Mat rgb;
  if (img.channels() == 3)
    cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  else if (img.channels() == 4)
    cv::cvtColor(img, rgb, cv::COLOR_BGRA2RGB);
  else
    rgb = img;
  return rgb;
}

// --------------------------------------------------------------------------- inputs

TrainingInputs InputsFromTask(const Task& task, const TrainConfig& config, uint64_t seed) {
  TrainingInputs in;
  TrainingState& s = in.state;
  // Digit-labelled regions (writing): writing presets, digit pretraining.
  const bool digits = WritesDigits(task);
  const RealDigits real = digits ? OpenRealDigits(config) : RealDigits{};
  s.config = ConfigForTask(config, digits);
  s.seed = seed;
  s.task = task.Name();
  s.points = kDemoPoints;
  s.alpha = EffectiveAlpha(config, digits);
  in.robot = task.Robot();
  in.robot_name = task.RobotName();
  const ImageSpec im = task.Image();
  in.native_width = im.width, in.native_height = im.height, in.channels = im.channels;
  const int dof = in.robot.dof;
  for (int j = 0; j < dof; ++j) s.joint_names.push_back("j" + std::to_string(j + 1));
  int m = task.RegionCount(Split::kTrain);
  if (config.regions > 0) m = std::min(m, config.regions);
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
    o.q.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
    o.has_object = true;
    o.object[0] = scene.object.x, o.object[1] = scene.object.y, o.object[2] = scene.object.z;
    o.label = scene.label;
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
    o.has_object = true;
    o.object[0] = digits ? scene.object.x : uniform(lo[0] - 0.03, hi[0] + 0.03);
    o.object[1] = digits ? scene.object.y : uniform(lo[1] - 0.03, hi[1] + 0.03);
    o.object[2] = scene.object.z;
    o.label = scene.label;
    o.q.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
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
    o.has_object = true;
    o.object[0] = scene.object.x, o.object[1] = scene.object.y, o.object[2] = scene.object.z;
    o.label = scene.label;
    o.q.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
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
  int m = int(ds.regions.size());
  if (config.regions > 0) m = std::min(m, config.regions);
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
  s.config = ConfigForTask(config, digits);
  s.config.demos_per_region = 1;
  s.alpha = EffectiveAlpha(config, digits);
  return in;
}

// --------------------------------------------------------------------------- executors

// Regions are shared among the ranks (comm.h); each renders, runs and judges its own.
std::vector<RegionRun> SimExecutor::Execute(const TrainingState& state,
                                            const std::vector<uint8_t>& bytes, int round) {
  RuntimePolicy policy(bytes);
  const int dof = policy.model().dof();
  auto region_runs = [&](int i) {
    json out = json::array();
    for (int k = 0; k < state.config.obs_per_region; ++k) {
      RegionRun run;
      run.region = i;
      Observation& o = run.observation;
      o.region = i;
      o.round = round + 1;
      o.seed = Mix(state.seed, uint64_t(round + 1), i, k);
      const Scene scene = task_.SampleScene(Split::kTrain, i, o.round, o.seed);
      o.q.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
      o.has_object = true;
      o.object[0] = scene.object.x, o.object[1] = scene.object.y, o.object[2] = scene.object.z;
      o.label = scene.label;
      if (k == 0) {  // the execution that is judged
        const JointTrajectory t = policy.Run(task_.RenderObservation(scene), o.q.data());
        const Verdict v = task_.Judge(scene, t);
        run.success = v.success;
        run.executed = t.q;
        for (const auto& r : v.reasons) run.why += (run.why.empty() ? "" : "; ") + r;
      }
      out.push_back({{"success", run.success},
                     {"executed", run.executed},
                     {"why", run.why},
                     {"observation", ObservationToJson(o)}});
    }
    return ToBytes(out);
  };
  // One thread per rank: the policy's arena is not shared between threads.
  const auto shared = ShareIndexed(TrainingComm(), int(state.region_names.size()), 1, region_runs);
  std::vector<RegionRun> runs;
  for (int i = 0; i < int(shared.size()); ++i)
    for (const json& j : FromBytes(shared[i])) {
      RegionRun run;
      run.region = i;
      run.success = j.at("success");
      run.executed = j.at("executed").get<std::vector<double>>();
      run.why = j.at("why");
      run.observation = ObservationFromJson(j.at("observation"));
      runs.push_back(std::move(run));
    }
  return runs;
}

std::vector<RegionRun> RecordingExecutor::Execute(const TrainingState& state,
                                                  const std::vector<uint8_t>& bytes, int round) {
  Recording rec;
  const RecordingError e = ReadRecording(dir_, &rec);
  if (!e.ok()) throw std::runtime_error(e.message);
  const std::vector<Label> all = ReadLabelsCsv(labels_, state.region_names);
  Model model;
  uint64_t hash = 0;
  if (Model::LoadBytes(bytes.data(), bytes.size(), &model).ok()) hash = model.content_hash();
  std::vector<RegionRun> runs;
  int n = 0;
  std::map<std::string, int> labelled;  // run id -> line of its label
  for (const Label& l : all) {
    if (l.round != round) continue;
    const std::string where = labels_ + ":" + std::to_string(l.line);
    const RecordedRun* r = nullptr;
    if (!l.run.empty()) {
      for (const auto& x : rec.runs)
        if (x.id == l.run) r = &x;
      if (!r) throw LabelsError(where + ": run '" + l.run + "' is not in " + dir_);
    } else {
      if (n >= int(rec.runs.size()))
        throw LabelsError(where + ": more labels for round " + std::to_string(round) +
                          " than runs in " + dir_ + " (" + std::to_string(rec.runs.size()) + ")");
      r = &rec.runs[n];
    }
    ++n;
    // One verdict per run: a run labelled twice (two regions, or 1 and 0) is ambiguous.
    if (const auto [it, fresh] = labelled.emplace(r->id, l.line); !fresh)
      throw LabelsError(where + ": run '" + r->id + "' is already labelled at line " +
                        std::to_string(it->second));
    if (r->points != state.points || r->dof != int(state.joint_names.size()))
      throw std::runtime_error(dir_ + "/" + r->id + ": trajectory is " + std::to_string(r->points) +
                               "x" + std::to_string(r->dof) + ", the model's is " +
                               std::to_string(state.points) + "x" +
                               std::to_string(state.joint_names.size()));
    if (hash != 0 && r->model_hash != 0 && r->model_hash != hash)
      throw std::runtime_error(dir_ + "/" + r->id + ": recorded with model hash " +
                               std::to_string(r->model_hash) + ", but round " +
                               std::to_string(round) + "'s model has " + std::to_string(hash));
    RegionRun run;
    run.region = l.region;
    run.success = l.success;
    run.executed.assign(r->trajectory.begin(), r->trajectory.end());
    run.observation.region = l.region;
    run.observation.round = round + 1;
    run.observation.image = rec.ImagePath(*r);
    run.observation.q = r->q;
    run.why = "label " + where;
    runs.push_back(std::move(run));
  }
  if (runs.empty()) throw LabelsError(labels_ + ": no labels for round " + std::to_string(round));
  if (labelled.size() < rec.runs.size())
    for (const auto& x : rec.runs)
      if (!labelled.count(x.id))
        throw LabelsError(labels_ + ": run '" + x.id + "' of " + dir_ + " has no label for round " +
                          std::to_string(round) + " (" + std::to_string(labelled.size()) +
                          " labels, " + std::to_string(rec.runs.size()) + " runs)");
  return runs;
}

// --------------------------------------------------------------------------- trainer

HndpTrainer::HndpTrainer(TrainingInputs inputs, const ImageSource* images)
    : inputs_(std::move(inputs)), images_(images) {
  TrainingState& s = inputs_.state;
  if (s.experts.empty()) throw std::invalid_argument("no training regions");
  if (s.observations.empty()) throw std::invalid_argument("no observations to train on");
  const auto t0 = std::chrono::steady_clock::now();
  FitExperts(nullptr);
  times_.fit = Seconds(t0);
  s.phase = "pretrain";
  s.round = 0;
  s.epoch = 0;
}

std::unique_ptr<HndpTrainer> HndpTrainer::Resume(const std::string& path, TrainingInputs inputs,
                                                 const ImageSource* images) {
  const nn::Checkpoint ck = nn::LoadCheckpoint(path);
  std::unique_ptr<HndpTrainer> t(new HndpTrainer(std::move(inputs), images));
  TrainingState saved = StateFromJson(ck.meta.at("state"));
  const TrainingState& fresh = t->inputs_.state;
  if (saved.seed != fresh.seed || saved.task != fresh.task ||
      TrainConfigForTaskJson(saved.config, WritesDigits(saved)) !=
          TrainConfigForTaskJson(fresh.config, WritesDigits(fresh)) ||
      saved.region_names != fresh.region_names)
    throw std::runtime_error(path + ": checkpoint was made with another task, seed or config");
  t->inputs_.state = std::move(saved);
  t->net_ = std::make_unique<nn::Network<float>>(nn::NetworkFromCheckpoint(ck));
  t->adam_steps_ = ck.has_adam ? ck.adam_steps : 0;
  t->adam_m_ = ck.adam_m;
  t->adam_v_ = ck.adam_v;
  return t;
}

void HndpTrainer::FitExperts(const std::vector<std::vector<double>>* couple) {
  TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const int dof = inputs_.robot.dof;
  DmpFitOptions fo;
  fo.settings = Settings(c, dof, s.points);
  fo.loss = ParseRobustLoss(c.robust_loss);
  for (int j = 0; j < dof; ++j) {
    fo.bounds.q_min.push_back(inputs_.robot.limits[j].q_min);
    fo.bounds.q_max.push_back(inputs_.robot.limits[j].q_max);
  }
  const bool vanilla = c.head == "vanilla";
  // The fits are shared among the ranks (comm.h), each on all its threads.
  auto fit = [&](int i) {
    Expert e = s.experts[i];
    const bool coupled = couple && !(*couple)[i].empty() && e.a > 0;
    const double wgt = coupled ? e.a * c.beta : 0;
    if (vanilla) {
      // GPS-style local expert: a free trajectory, argmin |x - demo|^2 +
      // a*beta |x - global|^2 in closed form.
      e.rollout = e.demo;
      if (coupled)
        for (size_t k = 0; k < e.rollout.size(); ++k)
          e.rollout[k] = (e.demo[k] + wgt * (*couple)[i][k]) / (1 + wgt);
    } else {
      DmpFitOptions o = fo;
      if (coupled) o.couple = (*couple)[i], o.couple_weight = wgt;
      const DmpFitResult r = FitDmp(e.demo, e.y0, std::vector<double>(dof, 0.0), o);
      e.w = r.params.w;
      e.goal = r.params.goal;
      e.rollout = r.fitted;
    }
    e.rmse = Rms(e.rollout, e.demo);
    return ToBytes(ExpertToJson(e));
  };
  const auto fitted = ShareIndexed(TrainingComm(), int(s.experts.size()),
                                   c.threads > 0 ? c.threads : nn::DefaultThreadCount(), fit);
  for (size_t i = 0; i < fitted.size(); ++i) s.experts[i] = ExpertFromJson(FromBytes(fitted[i]));
}

nn::NetworkSpec HndpTrainer::PolicySpec() const {
  const TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const int side_w = c.image > 0 ? c.image : inputs_.native_width;
  const int side_h = c.image > 0 ? c.image : inputs_.native_height;
  nn::NetworkSpec spec =
      nn::DefaultNetworkSpec(inputs_.robot, side_h, side_w, inputs_.channels, s.points, c.n_basis);
  spec.convs = c.convs;
  spec.hidden = c.hidden;
  spec.dmp = Settings(c, inputs_.robot.dof, s.points);
  for (int ch = 0; ch < 3; ++ch) spec.mean[ch] = 0.5f, spec.std[ch] = 0.25f;
  const int dof = inputs_.robot.dof;
  // Output scales from the round-0 local fits, so raw head outputs are O(1).
  for (int d = 0; d < dof; ++d) {
    double g = 0.05, w = 1.0, t = 0.05;
    for (const Expert& e : s.experts) {
      if (!e.goal.empty()) g = std::max(g, std::abs(e.goal[d] - e.y0[d]));
      for (int i = 0; i < c.n_basis && !e.w.empty(); ++i)
        w = std::max(w, std::abs(e.w[size_t(d) * c.n_basis + i]));
      for (int k = 0; k < s.points; ++k)
        t = std::max(t, std::abs(e.demo[size_t(k) * dof + d] - e.y0[d]));
    }
    spec.goal_scale[d] = float(g);
    spec.weight_scale[d] = float(w);
    spec.traj_scale[d] = float(t);
  }
  if (c.head == "vanilla") {
    spec.head = nn::HeadType::kVanilla;
    spec.vanilla_knots = c.vanilla_knots;
  }
  return spec;
}

// ------------------------------------------------------------------ shared steps

std::string FormatDuration(double s) {
  char b[32];
  if (s < 0 || !std::isfinite(s)) return "?";
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%dh%02dm", int(s / 3600), int(s / 60) % 60);
  else if (s >= 60)
    std::snprintf(b, sizeof b, "%dm%02ds", int(s / 60), int(s) % 60);
  else
    std::snprintf(b, sizeof b, "%ds", int(s));
  return b;
}

std::vector<float> PrepareFor(const cv::Mat& img, const nn::NetworkSpec& spec) {
  cv::Mat m = img;
  if (spec.image_channels == 1 && img.channels() == 3) cv::cvtColor(img, m, cv::COLOR_RGB2GRAY);
  if (spec.image_channels == 3 && img.channels() == 1) cv::cvtColor(img, m, cv::COLOR_GRAY2RGB);
  return nn::PrepareImage(m.data, m.cols, m.rows, m.channels(), m.step[0], spec);
}

std::vector<std::vector<float>> PrepareShared(const ImageSource& images,
                                              const std::vector<const Observation*>& observations,
                                              const nn::NetworkSpec& spec) {
  // One thread per rank: image sources (renderers, decoders) are used by one thread today.
  const auto shared = ShareIndexed(TrainingComm(), int(observations.size()), 1, [&](int k) {
    const std::vector<float> img = PrepareFor(images.Load(*observations[k]), spec);
    std::vector<uint8_t> b(img.size() * sizeof(float));
    if (!b.empty()) std::memcpy(b.data(), img.data(), b.size());
    return b;
  });
  std::vector<std::vector<float>> out(shared.size());
  for (size_t k = 0; k < shared.size(); ++k) {
    out[k].resize(shared[k].size() / sizeof(float));
    if (!out[k].empty()) std::memcpy(out[k].data(), shared[k].data(), shared[k].size());
  }
  return out;
}

// The first policy is the mean expert (driver_steps.h).
void StartHeadAtMeanExpert(nn::Network<float>& net, const TrainingState& s) {
  const nn::NetworkSpec& spec = net.spec();
  if (!spec.trajectory_head() || s.experts.empty()) return;
  const int last = net.dense_count() - 1;
  const nn::Dense<float>& head = net.dense(last);
  float* weights = net.parameters().data() + net.dense_offset(last);
  float* bias = weights + head.in() * head.out();
  std::fill(weights, bias, 0.0f);
  const int dof = spec.dof(), points = spec.dmp.points;
  std::vector<double> mean(size_t(head.out()), 0.0);
  const double share = 1.0 / double(s.experts.size());
  for (const Expert& e : s.experts) {
    if (spec.head == nn::HeadType::kNdp) {
      if (e.goal.empty()) return;
      const int n = spec.dmp.n_basis;
      for (int d = 0; d < dof; ++d) {
        mean[size_t(d) * (n + 1)] += share * (e.goal[d] - e.y0[d]) / spec.goal_scale[d];
        for (int i = 0; i < n; ++i)
          mean[size_t(d) * (n + 1) + 1 + i] +=
              share * e.w[size_t(d) * n + i] / spec.weight_scale[d];
      }
    } else {
      const int knots = head.out() / dof;
      const double spacing = knots > 1 ? double(points - 1) / (knots - 1) : 0.0;
      for (int k = 0; k < knots; ++k) {
        const size_t t = size_t(std::lround(k * spacing));
        for (int d = 0; d < dof; ++d)
          mean[size_t(k) * dof + d] += share * (e.demo[t * dof + d] - e.y0[d]) / spec.traj_scale[d];
      }
    }
  }
  for (int i = 0; i < head.out(); ++i) bias[i] = float(mean[size_t(i)]);
}

void HndpTrainer::Save(const RunOptions& o) const {
  // Every rank holds the same state; the first alone writes it.
  if (o.checkpoint_path.empty() || !net_ || !TrainingComm().lead()) return;
  nn::Adam adam(net_->parameter_count(), {});
  if (adam_steps_ > 0) adam.Restore(adam_steps_, adam_m_, adam_v_);
  json meta = {{"state", StateToJson(inputs_.state)}};
  nn::SaveCheckpoint(o.checkpoint_path,
                     nn::MakeCheckpoint(*net_, adam_steps_ > 0 ? &adam : nullptr, meta));
  if (o.on_checkpoint) o.on_checkpoint();
}

void HndpTrainer::Distill(const RunOptions& o, int* budget, bool last) {
  TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const nn::NetworkSpec& spec = net_->spec();
  if (int(s.history.size()) <= s.round) {
    RoundSummary r;
    r.round = s.round;
    double rm = 0;
    for (const Expert& e : s.experts) rm += e.rmse / double(s.experts.size());
    r.local_rmse = c.local_to_global ? rm : 0;
    r.observations = int(s.observations.size());
    s.history.push_back(r);
  }
  RoundSummary& sum = s.history[s.round];
  const auto t0 = std::chrono::steady_clock::now();
  // Samples: every observation learns its expert's rollout (L_BC) and demo (L_g);
  // without local-to-global the demo is the only target.
  {
    std::vector<const Observation*> fresh;
    for (size_t k = prepared_.size(); k < s.observations.size(); ++k)
      fresh.push_back(&s.observations[k]);
    for (auto& img : PrepareShared(*images_, fresh, spec)) prepared_.push_back(std::move(img));
  }
  std::vector<std::vector<float>> local(s.experts.size()), demo(s.experts.size());
  for (size_t i = 0; i < s.experts.size(); ++i) {
    local[i] = ToFloat(c.local_to_global ? s.experts[i].rollout : s.experts[i].demo);
    demo[i] = ToFloat(s.experts[i].demo);
  }
  std::vector<std::vector<float>> qs;
  for (const Observation& x : s.observations) qs.push_back(ToFloat(x.q));
  std::vector<DistillSample> samples;
  for (size_t k = 0; k < s.observations.size(); ++k) {
    DistillSample d;
    d.image = prepared_[k].data();
    d.q = qs[k].data();
    d.local = local[s.observations[k].expert].data();
    d.demo = c.local_to_global ? demo[s.observations[k].expert].data() : nullptr;
    samples.push_back(d);
  }
  DistillOptions opt;
  opt.alpha = s.alpha;
  opt.velocity_weight = c.velocity_weight;
  opt.rest_weight = c.rest_weight;
  opt.rest_points = std::max(1, int(std::lround(0.5 / spec.control_period)));
  opt.batch_size = c.batch;
  opt.threads = c.threads;
  opt.adam.learning_rate = c.lr;
  opt.adam.max_grad_norm = c.max_grad_norm;
  const int total = c.rounds * c.epochs;
  Progress bar(o.progress, total);
  char what[48];
  std::snprintf(what, sizeof what, "round %d/%d distill", s.round + 1, c.rounds);
  const double now = double(samples.size());
  auto work_left = [&] {
    return DistillImagesLeft(c, s.round, s.epoch, int(samples.size()), int(s.region_names.size()),
                             last ? s.round + 1 : c.rounds);
  };
  int here = 0;
  while (s.epoch < c.epochs) {
    if (o.max_epochs > 0 && *budget <= 0) return;
    opt.seed = Mix(s.seed, 0xD157, uint64_t(s.round), uint64_t(s.epoch));
    opt.adam.learning_rate = DistillLearningRate(c, s.round, s.epoch);
    Distiller dist(net_.get(), opt);
    if (adam_steps_ > 0) dist.optimizer().Restore(adam_steps_, adam_m_, adam_v_);
    const DistillStats st = dist.RunEpoch(samples);
    times_.steps += st.steps;
    adam_steps_ = dist.optimizer().steps();
    adam_m_ = dist.optimizer().first_moment();
    adam_v_ = dist.optimizer().second_moment();
    sum.loss = st.loss, sum.l_bc = st.l_bc, sum.l_g = st.l_g;
    ++s.epoch;
    --*budget;
    ++here;
    bar.Update(s.round * c.epochs + s.epoch, what, st.loss, here * now, work_left());
    if (s.epoch < c.epochs) Save(o);
  }
  bar.Newline();
  if (c.epochs == 0) {
    Distiller dist(net_.get(), opt);
    const DistillStats st = dist.Evaluate(samples);
    sum.loss = st.loss, sum.l_bc = st.l_bc, sum.l_g = st.l_g;
  }
  sum.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  adam_steps_ = 0;
  adam_m_.clear();
  adam_v_.clear();
  s.phase = "judge";
  s.epoch = 0;
  // Before the checkpoint: a run killed in between redoes the last epoch and
  // hands the model out again; after it, the model would be lost.
  if (o.on_model) o.on_model(s.round, ModelBytes());
  Save(o);
}

std::vector<uint8_t> HndpTrainer::ModelBytes() const {
  ExportInfo info;
  info.name = "hndp-" + inputs_.state.task;
  info.task = inputs_.state.task;
  info.seed = inputs_.state.seed;
  if (!inputs_.robot_name.empty()) info.robot_name = inputs_.robot_name;
  info.joint_names = inputs_.state.joint_names;
  info.dataset_id = inputs_.dataset_id;
  info.created_utc = "1970-01-01T00:00:00Z";  // fixed: model bytes depend on inputs + seed only
  return BuildModel(ToModelSpec(*net_, info));
}

void HndpTrainer::RefineRound(const std::vector<RegionRun>& runs) {
  TrainingState& s = inputs_.state;
  if (s.phase != "judge")
    throw std::logic_error("RefineRound: round " + std::to_string(s.round) + " is not finished");
  const size_t n = s.experts.size();
  const int regions = int(s.region_names.size());
  // a_i = 1 when the global policy succeeded in region i (any judged run);
  // the coupling target is the mean of its successful trajectories there.
  std::vector<std::vector<double>> mean(regions);
  std::vector<int> count(regions, 0);
  for (const RegionRun& r : runs) {
    if (r.region < 0 || r.region >= regions) throw std::out_of_range("run of an unknown region");
    if (!r.success || r.executed.empty()) continue;
    if (mean[r.region].empty()) mean[r.region].assign(r.executed.size(), 0.0);
    for (size_t k = 0; k < r.executed.size(); ++k) mean[r.region][k] += r.executed[k];
    ++count[r.region];
  }
  std::vector<std::vector<double>> couple(n);
  for (size_t i = 0; i < n; ++i) {
    Expert& e = s.experts[i];
    e.a = count[e.region] > 0 ? 1.0 : 0.0;
    if (e.a > 0) {
      couple[i] = mean[e.region];
      for (double& v : couple[i]) v /= count[e.region];
    }
  }
  if (s.config.local_to_global) FitExperts(&couple);
  // New observations, each assigned to one of its region's experts in turn.
  std::vector<int> first(regions, -1), per(regions, 0), seen(regions, 0);
  for (size_t i = 0; i < n; ++i) {
    if (first[s.experts[i].region] < 0) first[s.experts[i].region] = int(i);
    ++per[s.experts[i].region];
  }
  for (const Observation& x : s.observations) ++seen[x.region];
  for (const RegionRun& r : runs) {
    Observation x = r.observation;
    x.region = r.region;
    x.expert = first[r.region] + seen[r.region] % per[r.region];
    ++seen[r.region];
    s.observations.push_back(std::move(x));
  }
  s.round += 1;
  s.phase = "distill";
  s.epoch = 0;
}

bool HndpTrainer::Run(const std::function<RoundExecutor*(int)>& executor, const RunOptions& o) {
  TrainingState& s = inputs_.state;
  int budget = o.max_epochs;
  auto log = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  for (;;) {
    if (s.phase == "done") return true;
    if (o.max_epochs > 0 && budget <= 0 && s.phase != "judge") {
      Save(o);
      return false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (s.phase == "pretrain") {
      Pretrain(o, &budget);
      times_.pretrain += Seconds(t0);
    } else if (s.phase == "distill") {
      if (!net_) throw std::logic_error("distill without a network");
      // The round after this one is distilled here only if this one's model
      // is judged here (a robot round ends at the recordings).
      Distill(o, &budget, !executor || !executor(s.round));
      times_.distill += Seconds(t0);
    } else if (s.phase == "judge") {
      RoundExecutor* ex = executor ? executor(s.round) : nullptr;
      if (!ex) {
        Save(o);
        return false;
      }
      const std::vector<RegionRun> runs = ex->Execute(s, ModelBytes(), s.round);
      RoundSummary& sum = s.history[s.round];
      sum.judged = 0;
      sum.successes = 0;
      double lg = 0;
      long lgn = 0;
      for (const RegionRun& r : runs) {
        if (r.executed.empty()) continue;
        ++sum.judged;
        sum.successes += r.success ? 1 : 0;
        for (const Expert& e : s.experts)
          if (e.region == r.region && e.rollout.size() == r.executed.size()) {
            for (size_t k = 0; k < e.rollout.size(); ++k)
              lg += (r.executed[k] - e.rollout[k]) * (r.executed[k] - e.rollout[k]);
            lgn += long(e.rollout.size());
            break;
          }
      }
      sum.local_global_rms = lgn ? std::sqrt(lg / double(lgn)) : -1;
      char b[256];
      std::snprintf(b, sizeof b,
                    "round %d/%d: local RMSE %.4f rad, train success %d/%d (%.2f), loss %.5f "
                    "(L_BC %.5f, L_g %.5f), global-local RMS %.4f rad, %d observations, %.1f s",
                    s.round + 1, s.config.rounds, sum.local_rmse, sum.successes, sum.judged,
                    sum.judged ? double(sum.successes) / sum.judged : 0.0, sum.loss, sum.l_bc,
                    sum.l_g, sum.local_global_rms, sum.observations, sum.seconds);
      log(b);
      if (s.round + 1 < s.config.rounds) {
        RefineRound(runs);
      } else {
        s.phase = "done";
      }
      times_.judge += Seconds(t0);
      Save(o);
    } else {
      throw std::logic_error("unknown phase '" + s.phase + "'");
    }
  }
}

}  // namespace hndp::trainer::driver
