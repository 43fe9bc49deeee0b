// The checkpoint's state JSON (training_state.h) and the per-part JSON and
// CBOR the ranks exchange (state_json.h).
#include "driver/state_json.h"

#include "hndp/io/error.h"
#include "hndp/trainer/driver/training_state.h"

namespace hndp::trainer::driver {

using nlohmann::json;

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

namespace {
// By TrainingPhase's value.
constexpr const char* kPhaseNames[] = {"pretrain", "distill", "judge", "done"};
}  // namespace

const char* PhaseName(TrainingPhase phase) { return kPhaseNames[static_cast<int>(phase)]; }

TrainingPhase ParsePhase(const std::string& text) {
  for (TrainingPhase p : {TrainingPhase::kPretrain, TrainingPhase::kDistill, TrainingPhase::kJudge,
                          TrainingPhase::kDone})
    if (text == PhaseName(p)) return p;
  throw hndp::InputError("phase '" + text + "' is not one of pretrain, distill, judge, done");
}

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
          {"phase", PhaseName(s.phase)},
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
  s.phase = ParsePhase(j.at("phase").get<std::string>());
  s.round = j.at("round");
  s.epoch = j.at("epoch");
  s.alpha = j.at("alpha");
  return s;
}

bool WritesDigits(const TrainingState& s) {
  return std::any_of(s.observations.begin(), s.observations.end(),
                     [](const Observation& o) { return o.label >= 0; });
}

}  // namespace hndp::trainer::driver
