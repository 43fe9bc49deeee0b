#include "hndp/trainer/driver/train_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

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
    c.lr_write = 5e-5;
    c.obs_per_region = 1;
    c.writer_obs = 2;
    c.regions = 6;
    c.image = 32;
    c.n_basis = 20;
    c.convs = {{16, 5, 2, 0}, {16, 3, 1, 0}, {16, 3, 1, 0}};
    c.hidden = {40, 40};
    c.pretrain_scenes = 24;
    c.pretrain_epochs = 3;
    c.pretrain_lr = 3e-3;
    c.refine_lr = 0.25;
    c.refine_lr_write = 1.0;
    c.velocity_weight = 0.05;
    c.rest_weight = 1;
  } else if (budget == "small") {  // ./tools/demo: ~3 minutes for 5 scooping rounds on 2 cores
    c.rounds = 5;
    c.epochs = 60;
    c.batch = 16;
    c.lr = 3e-4;
    c.lr_write = 3e-5;
    c.refine_lr = 0.25;
    c.refine_lr_write = 1.0;  // 0.25: 29/40 held-out writers, 201/320 font photos; 1: 31, 233
    c.obs_per_region = 4;
    c.writer_obs = 60;  // 20: 36/50 held-out writers, 60: 40-43/50 (docs/HNDP.md)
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
    c.lr_write = 1.5e-5;
    c.refine_lr = 0.25;
    c.refine_lr_write = 1.0;
    c.obs_per_region = 5;
    c.writer_obs = 60;  // as small: fewer generalised worse there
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
  void Int(const std::string& f, int* out, int lo) {
    if (const json* v = Get(f)) {
      if (!v->is_number_integer() || v->get<long long>() < lo)
        Fail(f, "expected an integer >= " + std::to_string(lo) + ", got " + v->dump());
      *out = v->get<int>();
    }
  }
  void Num(const std::string& f, double* out, double lo, bool strict) {
    if (const json* v = Get(f)) {
      if (!v->is_number() || (strict ? v->get<double>() <= lo : v->get<double>() < lo))
        Fail(f, std::string("expected a number ") + (strict ? "> " : ">= ") + std::to_string(lo) +
                    ", got " + v->dump());
      *out = v->get<double>();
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

}  // namespace

TrainConfig ParseTrainConfig(const json& j, const std::string& source) {
  if (!j.is_object()) throw ConfigError(source + ": expected a JSON object");
  std::string budget = "small";
  Reader r{j, source, {}};
  r.Str("budget", &budget, {"tiny", "small", "paper"});
  TrainConfig c = BudgetPreset(budget);
  r.Int("rounds", &c.rounds, 1);
  r.Int("epochs", &c.epochs, 0);
  r.Int("batch", &c.batch, 1);
  if (const json* v = r.Get("lr")) {
    if (!v->is_number() || v->get<double>() <= 0)
      r.Fail("lr", "expected a number > 0, got " + v->dump());
    c.lr = v->get<double>();
    c.lr_write = c.lr;  // one rate for every task when given
  }
  if (const json* v = r.Get("alpha")) {
    if (!v->is_number() || v->get<double>() < 0)
      r.Fail("alpha", "expected a number >= 0, got " + v->dump());
    c.alpha = v->get<double>();
  }
  r.Num("beta", &c.beta, 0, false);
  r.Int("obs_per_region", &c.obs_per_region, 1);
  r.Int("writer_obs", &c.writer_obs, 0);
  if (const json* v = r.Get("pretrain_digits")) {
    if (!v->is_array() || v->empty())
      r.Fail("pretrain_digits", "expected a non-empty array of \"mnist\" or folders");
    c.pretrain_digits.clear();
    for (const json& e : *v) {
      if (!e.is_string() || e.get<std::string>().empty())
        r.Fail("pretrain_digits", "expected \"mnist\" or a folder, got " + e.dump());
      c.pretrain_digits.push_back(e.get<std::string>());
    }
  }
  r.Num("real_digits", &c.real_digits, 0, false);
  if (c.real_digits > 1) r.Fail("real_digits", "expected a share 0..1");
  r.Int("regions", &c.regions, 0);
  r.Int("demos_per_region", &c.demos_per_region, 1);
  r.Bool("local_to_global", &c.local_to_global);
  r.Str("head", &c.head, {"ndp", "vanilla"});
  r.Int("image", &c.image, 0);
  if (c.image != 0 && c.image < 16) r.Fail("image", "expected 0 (native) or >= 16");
  r.Int("n_basis", &c.n_basis, 2);
  r.Str("forcing", &c.forcing, {"scaled", "unscaled"});
  r.Int("vanilla_knots", &c.vanilla_knots, 0);
  if (const json* v = r.Get("convs")) {
    if (!v->is_array() || v->empty())
      r.Fail("convs", "expected a non-empty array of [out_channels, kernel, stride]");
    c.convs.clear();
    for (size_t i = 0; i < v->size(); ++i) {
      const json& e = (*v)[i];
      if (!e.is_array() || e.size() != 3 || !e[0].is_number_integer() ||
          !e[1].is_number_integer() || !e[2].is_number_integer() || e[0].get<int>() < 1 ||
          e[1].get<int>() < 1 || e[2].get<int>() < 1)
        r.Fail("convs", "entry " + std::to_string(i) + " is not [out_channels, kernel, stride]");
      c.convs.push_back({e[0].get<int>(), e[1].get<int>(), e[2].get<int>(), 0});
    }
  }
  if (const json* v = r.Get("hidden")) {
    if (!v->is_array()) r.Fail("hidden", "expected an array of layer widths");
    c.hidden.clear();
    for (const json& e : *v) {
      if (!e.is_number_integer() || e.get<int>() < 1)
        r.Fail("hidden", "expected positive integers, got " + e.dump());
      c.hidden.push_back(e.get<int>());
    }
  }
  r.Int("pretrain_scenes", &c.pretrain_scenes, 0);
  r.Int("pretrain_epochs", &c.pretrain_epochs, 0);
  r.Num("pretrain_lr", &c.pretrain_lr, 0, true);
  r.Num("velocity_weight", &c.velocity_weight, 0, false);
  r.Num("rest_weight", &c.rest_weight, 0, false);
  r.Num("refine_lr", &c.refine_lr, 0, true);
  if (r.Get("refine_lr")) c.refine_lr_write = c.refine_lr;  // every task's when given
  r.Str("lr_schedule", &c.lr_schedule, {"cosine", "constant"});
  r.Num("max_grad_norm", &c.max_grad_norm, 0, false);
  r.Int("threads", &c.threads, 0);
  r.Str("robust_loss", &c.robust_loss, {});
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!r.seen.count(it.key()))
      throw ConfigError(source + ": unknown field '" + it.key() + "' (see docs/HNDP.md)");
  return c;
}

TrainConfig ReadTrainConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  return ParseTrainConfig(j, path);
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
            {"head", c.head},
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

TrainConfig ConfigForTask(const TrainConfig& c, bool digits) {
  TrainConfig as_trained = c;
  as_trained.lr = EffectiveLearningRate(c, digits);
  if (digits) as_trained.refine_lr = c.refine_lr_write;
  return as_trained;
}

json TrainConfigForTaskJson(const TrainConfig& c, bool digits) {
  json j = TrainConfigToJson(ConfigForTask(c, digits));
  if (!digits)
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

double DefaultAlpha(bool digits) { return digits ? 1.0 : 0.5; }

double EffectiveLearningRate(const TrainConfig& c, bool digits) {
  return digits ? c.lr_write : c.lr;
}

}  // namespace hndp::trainer::driver
