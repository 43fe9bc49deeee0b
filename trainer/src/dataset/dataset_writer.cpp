// `hndp sim dataset`: a simulated task's regions written as a dataset.
#include <cstdio>
#include <filesystem>

#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/dataset.h"

namespace hndp::trainer {

namespace fs = std::filesystem;
using nlohmann::json;

DatasetSummary WriteSimulatedDataset(const Task& task, const DatasetRequest& req,
                                     const std::string& dir) {
  if (req.observations_per_region < 1) {
    throw std::invalid_argument("observations per region must be >= 1");
  }
  fs::create_directories(fs::path(dir) / "demos");
  fs::create_directories(fs::path(dir) / "images");
  DatasetSummary summary;
  const ImageSpec spec = task.Image();
  json regions = json::array();
  const int n = task.RegionCount(req.split);
  for (int r = 0; r < n; ++r) {
    const Region region = task.GetRegion(req.split, r);
    const Scene nominal = task.NominalScene(req.split, r);
    char name[64];
    std::snprintf(name, sizeof name, "demos/region_%02d.csv", r);
    const std::string demo_file = name;
    WriteTrajectoryCsv((fs::path(dir) / demo_file).string(), nominal, task.ExpertDemo(nominal));
    ++summary.demos;
    json observations = json::array();
    for (int k = 0; k < req.observations_per_region; ++k) {
      const uint64_t seed = req.seed * 1000003ull + static_cast<uint64_t>(k);
      const Scene scene = task.SampleScene(req.split, r, req.round, seed);
      std::snprintf(name, sizeof name, "images/r%02d_round%d_%03d.png", r, req.round, k);
      WriteImageAtomically((fs::path(dir) / name).string(), task.RenderObservation(scene));
      json o = {{"image", name},
                {"joint_state", std::vector<double>(scene.start_q.begin(), scene.start_q.end())},
                {"object",
                 {{"x", scene.object.x},
                  {"y", scene.object.y},
                  {"z", scene.object.z},
                  {"yaw", scene.object.yaw}}},
                {"round", scene.round},
                {"seed", seed}};
      if (scene.label >= 0) o["label"] = scene.label;
      if (!scene.extra.empty()) o["extra"] = scene.extra;
      observations.push_back(std::move(o));
      ++summary.observations;
    }
    json rj = {{"id", region.id},
               {"name", region.name},
               {"demo", demo_file},
               {"object",
                {{"x", region.object.x},
                 {"y", region.object.y},
                 {"z", region.object.z},
                 {"yaw", region.object.yaw}}},
               {"observations", observations}};
    if (region.label >= 0) rj["label"] = region.label;
    regions.push_back(std::move(rj));
    ++summary.regions;
  }
  json meta = task.Metadata();
  meta["name"] = task.Name();
  meta["split"] = SplitName(req.split);
  meta["round"] = req.round;
  meta["seed"] = req.seed;
  meta["image"] = {{"width", spec.width}, {"height", spec.height}, {"channels", spec.channels}};
  const json doc = {{"format", "hndp-dataset"},
                    {"schema_version", kDatasetSchemaVersion},
                    {"robot", RobotToJson(task.Robot(), task.RobotName())},
                    {"control_period_s", kControlPeriod},
                    {"trajectory_points", kDemoPoints},
                    {"task", meta},
                    {"regions", regions}};
  WriteFileAtomically((fs::path(dir) / "dataset.json").string(), doc.dump(2) + "\n");
  return summary;
}

}  // namespace hndp::trainer
