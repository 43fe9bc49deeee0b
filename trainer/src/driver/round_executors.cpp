// Who runs model k and judges it (round_executor.h): the simulated tasks, or
// the robot's recordings and an operator's labels.
#include "hndp/trainer/driver/round_executor.h"

#include <map>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/recording.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/evaluate.h"

#include "driver/driver_steps.h"
#include "driver/state_json.h"

namespace hndp::trainer::driver {

using nlohmann::json;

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
      SeeScene(scene, dof, &o);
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
  if (!e.ok()) throw hndp::InputError(e.message);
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
      throw hndp::InputError(dir_ + "/" + r->id + ": trajectory is " + std::to_string(r->points) +
                             "x" + std::to_string(r->dof) + ", the model's is " +
                             std::to_string(state.points) + "x" +
                             std::to_string(state.joint_names.size()));
    if (hash != 0 && r->model_hash != 0 && r->model_hash != hash)
      throw hndp::InputError(dir_ + "/" + r->id + ": recorded with model hash " +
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

}  // namespace hndp::trainer::driver
