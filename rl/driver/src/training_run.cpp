#include "hndp/rl/training_run.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/local_global.h"
#include "hndp/rl/policy_export.h"
#include "hndp/rl/regions.h"
#include "hndp/trainer/atomic_file.h"

namespace hndp::rl {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr char kMagic[8] = {'H', 'N', 'D', 'P', 'R', 'L', 'R', 'N'};
constexpr uint32_t kVersion = 1;
constexpr int kEnvs = 10, kStepsPerEnv = 50;  // one rollout: 500 env steps
constexpr int kStepsPerUpdate = kEnvs * kStepsPerEnv;
// The regions are the same for every run seed (so seeds vary the learners only).
constexpr uint64_t kRegionSeed = 1;

uint64_t Fnv1a(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

void PutU64(std::string& out, uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  out.append(b, 8);
}

uint64_t GetU64(const std::string& in, size_t* at, const std::string& file) {
  if (*at + 8 > in.size()) throw RunError(file + ": truncated");
  uint64_t v;
  std::memcpy(&v, in.data() + *at, 8);
  *at += 8;
  return v;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RunError(path + ": cannot be read");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

json SettingsJson(const RunSettings& s) {
  return json{{"task", s.task},
              {"method", RlMethodName(s.method)},
              {"steps", s.steps},
              {"seed", s.seed},
              {"regions", s.regions},
              {"local_updates", s.local_updates},
              {"global_updates", s.global_updates},
              {"kl_alpha", s.kl_alpha},
              {"eval_episodes", s.eval_episodes},
              {"eval_seed", s.eval_seed},
              {"log_points", s.log_points}};
}

json RowJson(const RunLogRow& r) {
  return json{{"chunk", r.chunk},
              {"env_steps", r.env_steps},
              {"eval_success", r.eval_success},
              {"eval_return", r.eval_return},
              {"train_success", r.train_success},
              {"train_return", r.train_return},
              {"train_episodes", r.train_episodes},
              {"wall_seconds", r.wall_seconds}};
}

}  // namespace

std::string RunSettingsError(const RunSettings& s) {
  const auto& tasks = TaskNames();
  if (std::find(tasks.begin(), tasks.end(), s.task) == tasks.end())
    return "task '" + s.task + "' is unknown (throw, pick, catch)";
  if (s.steps < kStepsPerUpdate || s.steps > kMaxRunSteps)
    return "steps " + std::to_string(s.steps) + " is outside [" + std::to_string(kStepsPerUpdate) +
           ", " + std::to_string(kMaxRunSteps) + "]";
  if (s.regions < 1 || s.regions > Regions::kMaxRegions)
    return "regions " + std::to_string(s.regions) + " is outside [1, 64]";
  if (s.local_updates < 0 || s.local_updates > 10000 || s.global_updates < 0 ||
      s.global_updates > 10000)
    return "local_updates / global_updates must be in [0, 10000]";
  if (!(s.kl_alpha >= 0 && s.kl_alpha <= 1e6)) return "kl_alpha must be in [0, 1e6]";
  if (s.eval_episodes < 1 || s.eval_episodes > kMaxEvalEpisodes)
    return "eval_episodes " + std::to_string(s.eval_episodes) + " is outside [1, " +
           std::to_string(kMaxEvalEpisodes) + "]";
  if (s.log_points < 1 || s.log_points > 10000) return "log_points must be in [1, 10000]";
  return {};
}

struct TrainingRun::Learners {
  // PPO, NDP-PPO, multi-action PPO.
  std::unique_ptr<PpoAgent> agent;
  std::vector<std::unique_ptr<Env>> envs;
  std::unique_ptr<RolloutCollector> collector;
  Rollout rollout;
  // H-NDP, DnC.
  std::shared_ptr<const Regions> regions;
  std::unique_ptr<LocalGlobalTrainer> lg;
  // The robot limits for export.
  std::unique_ptr<ContextSeededEnv> export_env;
};

TrainingRun::TrainingRun(const RunSettings& settings, const std::string& dir, bool resume)
    : settings_(settings), dir_(dir), learners_(std::make_unique<Learners>()) {
  if (const std::string e = RunSettingsError(settings); !e.empty()) throw RunError(e);
  const std::string run_json = dir + "/run.json";
  if (resume) {
    const RunSettings old = ReadSettings(dir);
    const json a = SettingsJson(old), b = SettingsJson(settings);
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (b.at(it.key()) != it.value())
        throw RunError(run_json + ": " + it.key() + " is " + it.value().dump() +
                       ", the command asks for " + b.at(it.key()).dump());
    }
  } else {
    if (fs::exists(run_json))
      throw RunError(dir +
                     " holds a run (run.json): --resume continues it, or choose another --out");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw RunError(dir + ": cannot create the folder");
    trainer::WriteFileAtomically(run_json, SettingsJson(settings).dump(2) + "\n");
  }

  const RlMethod method = settings.method;
  const std::string task = settings.task;
  learners_->export_env = std::make_unique<ContextSeededEnv>(task, 0);
  const EnvSpec& spec = learners_->export_env->spec();
  const PolicySpec policy = MethodPolicySpec(method, spec);
  PpoOptions options;
  options.envs = kEnvs;
  options.steps_per_env = kStepsPerEnv;
  options.minibatches = DecisionSteps(policy) > 1 ? 6 : 32;
  uint64_t s = settings.seed;
  if (!UsesRegions(method)) {
    total_updates_ = std::max<int64_t>(1, settings.steps / kStepsPerUpdate);
    chunk_updates_ =
        int(std::max<int64_t>(1, (total_updates_ + settings.log_points - 1) / settings.log_points));
    chunks_ = int((total_updates_ + chunk_updates_ - 1) / chunk_updates_);
    Learners& l = *learners_;
    l.agent = std::make_unique<PpoAgent>(policy, options, trainer::SplitMix64(s));
    std::vector<Env*> pointers;
    for (int e = 0; e < kEnvs; ++e) {
      l.envs.push_back(std::make_unique<ContextSeededEnv>(task, trainer::SplitMix64(s)));
      pointers.push_back(l.envs.back().get());
    }
    l.collector =
        std::make_unique<RolloutCollector>(pointers, UniformContexts(spec), trainer::SplitMix64(s));
  } else {
    const int m = settings.regions;
    const bool hndp = method == RlMethod::kHndp;
    const int64_t auto_updates =
        std::clamp<int64_t>(settings.steps / (int64_t(kStepsPerUpdate) * (m + 1) * 8), 1, 50);
    local_updates_ = settings.local_updates ? settings.local_updates : int(auto_updates);
    global_updates_ =
        hndp ? (settings.global_updates ? settings.global_updates : int(auto_updates)) : 0;
    const int64_t per_iteration =
        int64_t(kStepsPerUpdate) * (int64_t(m) * local_updates_ + global_updates_);
    chunks_ = int(std::max<int64_t>(1, settings.steps / per_iteration));
    LocalGlobalOptions lg;
    lg.method = hndp ? LocalGlobalMethod::kHndp : LocalGlobalMethod::kDnc;
    lg.local_updates = local_updates_;
    lg.global_updates = std::max(1, global_updates_);
    lg.kl_alpha = settings.kl_alpha;
    lg.total_iterations = chunks_;
    auto regions = std::make_shared<const Regions>(Regions::Fit(spec, m, kRegionSeed));
    learners_->regions = regions;
    std::vector<ContextSampler> samplers;
    for (int r = 0; r < m; ++r)
      samplers.push_back([regions, r](trainer::Rng& rng, std::span<double> context) {
        regions->Sample(r, rng, context);
      });
    EnvFactory factory = [task](uint64_t seed) -> std::unique_ptr<Env> {
      return std::make_unique<ContextSeededEnv>(task, seed);
    };
    learners_->lg =
        std::make_unique<LocalGlobalTrainer>(policy, options, lg, factory, std::move(samplers),
                                             UniformContexts(spec), trainer::SplitMix64(s));
  }
  if (resume) LoadCheckpoint();
}

TrainingRun::~TrainingRun() = default;

RunSettings TrainingRun::ReadSettings(const std::string& dir) {
  const std::string path = dir + "/run.json";
  if (!fs::exists(path)) throw RunError(path + ": no run here to resume");
  RunSettings s;
  try {
    const json j = json::parse(ReadFile(path));
    s.task = j.at("task").get<std::string>();
    if (!ParseRlMethod(j.at("method").get<std::string>(), &s.method))
      throw RunError(path + ": method '" + j.at("method").get<std::string>() + "' is unknown");
    s.steps = j.at("steps").get<int64_t>();
    s.seed = j.at("seed").get<uint64_t>();
    s.regions = j.at("regions").get<int>();
    s.local_updates = j.at("local_updates").get<int>();
    s.global_updates = j.at("global_updates").get<int>();
    s.kl_alpha = j.at("kl_alpha").get<double>();
    s.eval_episodes = j.at("eval_episodes").get<int>();
    s.eval_seed = j.at("eval_seed").get<uint64_t>();
    s.log_points = j.at("log_points").get<int>();
  } catch (const json::exception& e) {
    throw RunError(path + ": " + e.what());
  }
  if (const std::string e = RunSettingsError(s); !e.empty()) throw RunError(path + ": " + e);
  return s;
}

int64_t TrainingRun::env_steps() const {
  return learners_->lg ? learners_->lg->env_steps()
                       : learners_->agent->updates() * int64_t(kStepsPerUpdate);
}

PpoAgent& TrainingRun::policy() {
  return learners_->lg ? learners_->lg->global() : *learners_->agent;
}

std::vector<EpisodeStats> TrainingRun::Evaluate(int count, uint64_t seed) {
  ContextSeededEnv env(settings_.task, seed);
  std::vector<EpisodeStats> out;
  for (const auto& c : EvaluationContexts(env.spec(), count, seed))
    out.push_back(RunEvaluationEpisode(policy(), env, c));
  return out;
}

RunLogRow TrainingRun::Advance() {
  if (finished()) throw std::logic_error("training run: Advance after the last chunk");
  const auto start = std::chrono::steady_clock::now();
  Learners& l = *learners_;
  std::vector<EpisodeStats> episodes;
  if (l.lg) {
    LocalGlobalStats st = l.lg->Iterate();
    episodes = settings_.method == RlMethod::kHndp ? std::move(st.global_episodes)
                                                   : std::move(st.local_episodes);
  } else {
    const int64_t left = total_updates_ - l.agent->updates();
    for (int64_t u = 0; u < std::min<int64_t>(chunk_updates_, left); ++u) {
      l.collector->Collect(*l.agent, kStepsPerEnv, &l.rollout, &episodes);
      l.agent->Update(l.rollout, total_updates_);
    }
  }
  RunLogRow row;
  row.chunk = chunks_done() + 1;
  row.env_steps = env_steps();
  for (const EpisodeStats& e : episodes) {
    row.train_success += e.success;
    row.train_return += e.return_sum;
  }
  row.train_episodes = int(episodes.size());
  if (!episodes.empty()) {
    row.train_success /= double(episodes.size());
    row.train_return /= double(episodes.size());
  }
  const std::vector<EpisodeStats> eval = Evaluate(settings_.eval_episodes, settings_.eval_seed);
  for (const EpisodeStats& e : eval) {
    row.eval_success += e.success;
    row.eval_return += e.return_sum;
  }
  row.eval_success /= double(eval.size());
  row.eval_return /= double(eval.size());
  wall_offset_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  row.wall_seconds = wall_offset_;
  log_.push_back(row);
  // The log first: a stop before the checkpoint redoes this chunk on resume,
  // and the redone row replaces this one.
  WriteLog();
  WriteCheckpoint();
  const ExportInfo info{settings_.task, RlMethodName(settings_.method), settings_.seed,
                        row.env_steps};
  ExportPolicy(policy(), l.export_env->jaco(), info, dir_ + "/policy.hndp");
  return row;
}

void TrainingRun::WriteLog() const {
  std::string text;
  for (const RunLogRow& r : log_) text += RowJson(r).dump() + "\n";
  trainer::WriteFileAtomically(dir_ + "/log.jsonl", text);
}

void TrainingRun::WriteCheckpoint() const {
  std::string out(kMagic, sizeof kMagic);
  PutU64(out, kVersion);
  PutU64(out, uint64_t(settings_.method));
  PutU64(out, uint64_t(chunks_done()));
  std::vector<std::string> blobs;
  if (learners_->lg) {
    blobs.push_back(learners_->lg->SaveState());
  } else {
    blobs.push_back(learners_->agent->SaveState());
    blobs.push_back(learners_->collector->SaveState());
  }
  PutU64(out, blobs.size());
  for (const std::string& b : blobs) {
    PutU64(out, b.size());
    out += b;
  }
  PutU64(out, Fnv1a(out));
  trainer::WriteFileAtomically(dir_ + "/checkpoint.bin", out);
}

void TrainingRun::LoadCheckpoint() {
  const std::string path = dir_ + "/checkpoint.bin";
  if (!fs::exists(path)) return;  // stopped before the first chunk ended
  const std::string in = ReadFile(path);
  if (in.size() < sizeof kMagic + 8 || std::memcmp(in.data(), kMagic, sizeof kMagic) != 0)
    throw RunError(path + ": not an hndp RL checkpoint");
  size_t sum_at = in.size() - 8;
  if (Fnv1a(in.substr(0, sum_at)) != GetU64(in, &sum_at, path))
    throw RunError(path + ": checksum mismatch (damaged file)");
  size_t at = sizeof kMagic;
  if (GetU64(in, &at, path) != kVersion) throw RunError(path + ": unsupported version");
  if (GetU64(in, &at, path) != uint64_t(settings_.method))
    throw RunError(path + ": written by another method");
  const uint64_t done = GetU64(in, &at, path);
  const uint64_t count = GetU64(in, &at, path);
  std::vector<std::string> blobs;
  for (uint64_t i = 0; i < count && i < 2; ++i) {
    const uint64_t n = GetU64(in, &at, path);
    if (n > in.size() - at) throw RunError(path + ": truncated");
    blobs.push_back(in.substr(at, n));
    at += n;
  }
  try {
    if (learners_->lg) {
      if (blobs.size() != 1) throw RunError(path + ": expected one learner state");
      learners_->lg->LoadState(blobs[0]);
    } else {
      if (blobs.size() != 2) throw RunError(path + ": expected agent and collector states");
      learners_->agent->LoadState(blobs[0]);
      learners_->collector->LoadState(blobs[1]);
    }
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const RunError*>(&e)) throw;
    throw RunError(path + ": " + e.what());
  }
  // The log's rows up to the checkpoint.
  const std::string log_path = dir_ + "/log.jsonl";
  std::istringstream lines(fs::exists(log_path) ? ReadFile(log_path) : std::string());
  std::string line;
  for (int n = 1; log_.size() < done && std::getline(lines, line); ++n) {
    try {
      const json j = json::parse(line);
      RunLogRow r;
      r.chunk = j.at("chunk").get<int>();
      r.env_steps = j.at("env_steps").get<int64_t>();
      r.eval_success = j.at("eval_success").get<double>();
      r.eval_return = j.at("eval_return").get<double>();
      r.train_success = j.at("train_success").get<double>();
      r.train_return = j.at("train_return").get<double>();
      r.train_episodes = j.at("train_episodes").get<int>();
      r.wall_seconds = j.at("wall_seconds").get<double>();
      log_.push_back(r);
    } catch (const json::exception& e) {
      throw RunError(log_path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  if (log_.size() != done)
    throw RunError(log_path + ": " + std::to_string(log_.size()) + " rows, the checkpoint has " +
                   std::to_string(done) + " chunks");
  wall_offset_ = log_.empty() ? 0 : log_.back().wall_seconds;
}

}  // namespace hndp::rl
