#include "hndp/trainer/driver/train_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "hndp/trainer/dataset.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/input_range.h"
#include "hndp/trainer/json_file.h"
#include "hndp/trainer/path_inside.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

using nlohmann::json;

TrainConfig BudgetPreset(const std::string& budget) {
  TrainConfig c;
  c.budget = budget;
  if (budget == "tiny") {  // CI: seconds per method
    c.rounds = 3;
    c.epochs = 3;
    c.batch = 8;
    c.lr = 3e-3;
    c.obs_per_region = 1;
    c.regions = 6;
    c.image = 32;
    c.n_basis = 20;
    c.convs = {{16, 5, 2, 0}, {16, 3, 1, 0}, {16, 3, 1, 0}};
    c.hidden = {40, 40};
    c.pretrain_scenes = 24;
    c.pretrain_epochs = 3;
    c.pretrain_lr = 3e-3;
    c.refine_lr = 0.25;
    c.velocity_weight = 0.05;
    c.rest_weight = 1;
  } else if (budget == "small") {  // ./tools/demo: ~3 minutes for 5 scooping rounds on 2 cores
    c.rounds = 5;
    c.epochs = 60;
    c.batch = 16;
    c.lr = 3e-4;
    c.refine_lr = 0.25;
    c.obs_per_region = 4;
    c.regions = 0;
    c.image = 64;
    c.n_basis = 30;
    c.convs = {{32, 7, 2, 0}, {16, 5, 1, 0}, {16, 5, 1, 0}};
    c.pretrain_scenes = 1000;
    c.pretrain_epochs = 20;
    c.pretrain_lr = 2e-3;
    c.velocity_weight = 0.05;
    c.rest_weight = 1;
  } else if (budget == "paper") {  // the paper's network and image sizes (appendix)
    c.rounds = 5;
    c.epochs = 100;
    c.batch = 32;
    c.lr = 1.5e-4;  // the small budget's rates halved, not tuned at this budget
    c.refine_lr = 0.25;
    c.obs_per_region = 5;
    c.regions = 0;
    c.image = 0;
    c.n_basis = 30;
    c.convs = {{64, 7, 2, 0}, {32, 5, 1, 0}, {32, 5, 1, 0}};
    c.pretrain_scenes = 1000;
    c.pretrain_epochs = 20;
    c.velocity_weight = 0.05;
    c.rest_weight = 1;
  } else {
    throw ConfigError("unknown budget '" + budget + "' (known: tiny, small, paper)");
  }
  return c;
}

namespace {

struct Reader {
  const json& j;
  const std::string& src;
  std::set<std::string> seen;

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw ConfigError(src + ": field '" + field + "': " + what);
  }
  const json* Get(const std::string& f) {
    seen.insert(f);
    auto it = j.find(f);
    return it == j.end() ? nullptr : &*it;
  }
  // An integer in [lo, hi] (the ceiling is checked before any work).
  void Int(const std::string& f, int* out, int lo, int hi) {
    if (const json* v = Get(f)) {
      if (!v->is_number_integer())
        Fail(f, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got " + v->dump());
      const double d =
          v->is_number_unsigned() ? double(v->get<uint64_t>()) : double(v->get<long long>());
      if (const std::string bad = OutOfRange(d, lo, hi); !bad.empty()) Fail(f, bad);
      *out = v->get<int>();
    }
  }
  // A number in [lo, hi], or (lo, hi] when `strict`.
  void Num(const std::string& f, double* out, double lo, bool strict, double hi) {
    if (const json* v = Get(f)) {
      if (!v->is_number()) Fail(f, "expected a number, got " + v->dump());
      const double d = v->get<double>();
      if (strict && !(d > lo))
        Fail(f, "must be in (" + ShortNumber(lo) + ", " + ShortNumber(hi) + "], got " + v->dump());
      if (const std::string bad = OutOfRange(d, lo, hi); !bad.empty()) Fail(f, bad);
      *out = d;
    }
  }
  void Bool(const std::string& f, bool* out) {
    if (const json* v = Get(f)) {
      if (!v->is_boolean()) Fail(f, "expected true or false, got " + v->dump());
      *out = v->get<bool>();
    }
  }
  void Str(const std::string& f, std::string* out, const std::vector<std::string>& allowed) {
    if (const json* v = Get(f)) {
      if (!v->is_string()) Fail(f, "expected a string, got " + v->dump());
      const std::string s = v->get<std::string>();
      if (!allowed.empty()) {
        bool ok = false;
        std::string list;
        for (const auto& a : allowed) ok |= a == s, list += (list.empty() ? "" : ", ") + a;
        if (!ok) Fail(f, "'" + s + "' is not one of " + list);
      }
      *out = s;
    }
  }
};

// Every field but the budget, those `r.j` has, onto `c`.
void ReadFields(Reader& r, TrainConfig& c) {
  r.Int("rounds", &c.rounds, 1, kMaxRounds);
  r.Int("epochs", &c.epochs, 0, kMaxEpochs);
  r.Int("batch", &c.batch, 1, 4096);
  r.Num("lr", &c.lr, 0, true, 1);
  if (r.Get("alpha")) r.Num("alpha", &c.alpha, 0, false, 1e6);
  r.Num("beta", &c.beta, 0, false, 1e6);
  r.Int("obs_per_region", &c.obs_per_region, 1, kMaxObservationsPerRegion);
  r.Int("writer_obs", &c.writer_obs, 0, kMaxObservationsPerRegion);
  if (const json* v = r.Get("pretrain_digits")) {
    if (!v->is_array() || v->empty() || v->size() > size_t(kMaxPretrainDigitSources))
      r.Fail("pretrain_digits", "expected 1.." + std::to_string(kMaxPretrainDigitSources) +
                                    " entries, \"mnist\" or folders");
    c.pretrain_digits.clear();
    for (const json& e : *v) {
      if (!e.is_string() || e.get<std::string>().empty())
        r.Fail("pretrain_digits", "expected \"mnist\" or a folder, got " + e.dump());
      c.pretrain_digits.push_back(e.get<std::string>());
    }
  }
  r.Num("real_digits", &c.real_digits, 0, false, 1);
  r.Int("regions", &c.regions, 0, kMaxDatasetRegions);
  r.Int("demos_per_region", &c.demos_per_region, 1, 100);
  r.Bool("local_to_global", &c.local_to_global);
  std::string head = nn::HeadTypeName(c.head);
  r.Str("head", &head, {"ndp", "vanilla"});
  c.head = head == "vanilla" ? nn::HeadType::kVanilla : nn::HeadType::kNdp;
  r.Int("image", &c.image, 0, kMaxConfigImage);
  if (c.image != 0 && c.image < 16)
    r.Fail("image", "must be 0 (native) or in [16, " + std::to_string(kMaxConfigImage) + "], got " +
                        std::to_string(c.image));
  r.Int("n_basis", &c.n_basis, 2, kMaxBasis);
  r.Str("forcing", &c.forcing, {"scaled", "unscaled"});
  r.Int("vanilla_knots", &c.vanilla_knots, 0, 1000);
  if (const json* v = r.Get("convs")) {
    if (!v->is_array() || v->empty() || v->size() > size_t(kMaxConvs))
      r.Fail("convs", "expected 1.." + std::to_string(kMaxConvs) +
                          " entries [out_channels, kernel, stride]");
    c.convs.clear();
    for (size_t i = 0; i < v->size(); ++i) {
      const json& e = (*v)[i];
      const std::string f = "convs[" + std::to_string(i) + "]";
      if (!e.is_array() || e.size() != 3 || !e[0].is_number_integer() ||
          !e[1].is_number_integer() || !e[2].is_number_integer())
        r.Fail(f, "expected [out_channels, kernel, stride], got " + e.dump());
      const char* names[3] = {"out_channels", "kernel", "stride"};
      const int hi[3] = {kMaxConvChannels, kMaxConvKernel, kMaxConvStride};
      for (int k = 0; k < 3; ++k)
        if (const std::string bad = OutOfRange(e[k].get<double>(), 1, hi[k]); !bad.empty())
          r.Fail(f, std::string(names[k]) + " " + bad);
      c.convs.push_back({e[0].get<int>(), e[1].get<int>(), e[2].get<int>(), 0});
    }
  }
  if (const json* v = r.Get("hidden")) {
    if (!v->is_array() || v->size() > size_t(kMaxConvs))
      r.Fail("hidden",
             "expected an array of at most " + std::to_string(kMaxConvs) + " layer widths");
    c.hidden.clear();
    for (const json& e : *v) {
      if (!e.is_number_integer() || !OutOfRange(e.get<double>(), 1, kMaxHiddenWidth).empty())
        r.Fail("hidden", "widths must be integers in [1, " + std::to_string(kMaxHiddenWidth) +
                             "], got " + e.dump());
      c.hidden.push_back(e.get<int>());
    }
  }
  r.Int("pretrain_scenes", &c.pretrain_scenes, 0, 100000);
  r.Int("pretrain_epochs", &c.pretrain_epochs, 0, kMaxEpochs);
  r.Num("pretrain_lr", &c.pretrain_lr, 0, true, 1);
  r.Num("velocity_weight", &c.velocity_weight, 0, false, 1e6);
  r.Num("rest_weight", &c.rest_weight, 0, false, 1e6);
  r.Num("refine_lr", &c.refine_lr, 0, true, 1e3);
  r.Str("lr_schedule", &c.lr_schedule, {"cosine", "constant"});
  r.Num("max_grad_norm", &c.max_grad_norm, 0, false, 1e6);
  r.Int("threads", &c.threads, 0, 1024);
  r.Str("robust_loss", &c.robust_loss, {});
  try {
    ParseRobustLoss(c.robust_loss);
  } catch (const std::invalid_argument& e) {
    r.Fail("robust_loss", e.what());
  }
}

}  // namespace

TrainConfig ParseTrainConfig(const json& j, const std::string& source) {
  if (!j.is_object()) throw ConfigError(source + ": expected a JSON object");
  std::string budget = "small";
  Reader r{j, source, {}};
  r.Str("budget", &budget, {"tiny", "small", "paper"});
  TrainConfig c = BudgetPreset(budget);
  ReadFields(r, c);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!r.seen.count(it.key()))
      throw ConfigError(source + ": unknown field '" + it.key() + "' (see docs/HNDP.md)");
    if (it.key() != "budget") c.given.insert(it.key());
  }
  return c;
}

TrainConfig ReadTrainConfig(const std::string& path) {
  json j;
  try {
    j = ReadJsonFile(path);
  } catch (const JsonFileError& e) {
    throw ConfigError(e.what());
  }
  TrainConfig c = ParseTrainConfig(j, path);
  // A folder named in the file is relative to the file's folder and stays
  // inside it (docs/FORMATS.md, "Paths"), as every path written in a file.
  const std::string folder = std::filesystem::path(path).parent_path().string();
  for (size_t i = 0; i < c.pretrain_digits.size(); ++i) {
    std::string& e = c.pretrain_digits[i];
    if (e == "mnist") continue;
    const std::string inside = ResolveInsideFolder(folder, e);
    if (inside.empty())
      throw ConfigError(path + ": field 'pretrain_digits[" + std::to_string(i) + "]': '" + e +
                        "' must be a folder inside the config's folder");
    e = inside;
  }
  return c;
}

json TrainConfigToJson(const TrainConfig& c) {
  json convs = json::array();
  for (const auto& l : c.convs) convs.push_back({l.out_channels, l.kernel, l.stride});
  json j = {{"budget", c.budget},
            {"rounds", c.rounds},
            {"epochs", c.epochs},
            {"batch", c.batch},
            {"lr", c.lr},
            {"alpha", c.alpha},
            {"beta", c.beta},
            {"obs_per_region", c.obs_per_region},
            {"writer_obs", c.writer_obs},
            {"pretrain_digits", c.pretrain_digits},
            {"real_digits", c.real_digits},
            {"regions", c.regions},
            {"demos_per_region", c.demos_per_region},
            {"local_to_global", c.local_to_global},
            {"head", nn::HeadTypeName(c.head)},
            {"image", c.image},
            {"n_basis", c.n_basis},
            {"forcing", c.forcing},
            {"vanilla_knots", c.vanilla_knots},
            {"convs", convs},
            {"hidden", c.hidden},
            {"pretrain_scenes", c.pretrain_scenes},
            {"pretrain_epochs", c.pretrain_epochs},
            {"pretrain_lr", c.pretrain_lr},
            {"velocity_weight", c.velocity_weight},
            {"rest_weight", c.rest_weight},
            {"refine_lr", c.refine_lr},
            {"lr_schedule", c.lr_schedule},
            {"max_grad_norm", c.max_grad_norm},
            {"threads", c.threads},
            {"robust_loss", c.robust_loss}};
  if (c.alpha < 0) j.erase("alpha");  // task default
  return j;
}

TrainConfig ConfigForTask(const TrainConfig& c, const TaskKind& task) {
  json defaults = TaskTrainingDefaults(task.name, task.digits, c.budget);
  // Only fields still at the preset's value, and not given in the JSON.
  const json mine = TrainConfigToJson(c), preset = TrainConfigToJson(BudgetPreset(c.budget));
  for (auto it = defaults.begin(); it != defaults.end();) {
    const std::string& f = it.key();
    if (c.given.count(f) || mine.value(f, json()) != preset.value(f, json()))
      it = defaults.erase(it);
    else
      ++it;
  }
  TrainConfig as_trained = c;
  Reader r{defaults, task.name + " training defaults", {}};
  ReadFields(r, as_trained);
  return as_trained;
}

json TrainConfigForTaskJson(const TrainConfig& c, const TaskKind& task) {
  json j = TrainConfigToJson(ConfigForTask(c, task));
  if (!task.digits)
    for (const char* k : {"writer_obs", "pretrain_digits", "real_digits"}) j.erase(k);
  return j;
}

double DistillLearningRate(const TrainConfig& c, int round, int epoch) {
  const double peak = round == 0 ? c.lr : c.lr * c.refine_lr;
  if (c.lr_schedule != "cosine" || c.epochs <= 1) return peak;
  const double lo = std::min(0.05 * c.lr, peak), f = double(epoch) / double(c.epochs - 1);
  return lo + 0.5 * (peak - lo) * (1 + std::cos(3.14159265358979323846 * f));
}

double DistillImagesLeft(const TrainConfig& c, int round, int epoch, int observations, int regions,
                         int end) {
  const double added = double(regions) * c.obs_per_region;
  double left = double(std::max(c.epochs - epoch, 0)) * observations;
  for (int r = round + 1; r < end; ++r)
    left += double(c.epochs) * (observations + (r - round) * added);
  return left;
}

int RegionsToTrain(const TrainConfig& c, int available, const std::string& of) {
  if (c.regions > available)
    throw ConfigError("config field 'regions': " + std::to_string(c.regions) + ", but " + of +
                      " has " + std::to_string(available) + " training regions (0 = all)");
  return c.regions > 0 ? c.regions : available;
}

}  // namespace hndp::trainer::driver
