// `hndp sim dataset`: a simulated task's regions written as a dataset.
#include <unistd.h>
#include <cstdio>
#include <filesystem>

#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/dataset.h"

namespace hndp::trainer {

namespace fs = std::filesystem;
using nlohmann::json;

DatasetSummary WriteSimulatedDataset(const Task& task, const DatasetRequest& req,
                                     const std::string& dir) {
  if (req.observations_per_region < 1 || req.observations_per_region > kMaxObservationsPerRegion) {
    throw std::invalid_argument("observations per region must be in [1, " +
                                std::to_string(kMaxObservationsPerRegion) + "]");
  }
  // Written into a fresh sibling folder, renamed into place when complete:
  // an interrupted run never leaves old and new files mixed under `dir`.
  std::string final_dir = dir;
  while (final_dir.size() > 1 && final_dir.back() == '/') final_dir.pop_back();
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    if (!fs::is_directory(final_dir, ec))
      throw DatasetError(final_dir + ": exists and is not a folder");
    if (!fs::is_empty(final_dir, ec) && !fs::exists(fs::path(final_dir) / "dataset.json", ec))
      throw DatasetError(final_dir +
                         ": a folder that is not a dataset (no dataset.json); not replacing it");
  }
  const std::string tmp_dir = final_dir + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp_dir, ec);
  fs::create_directories(fs::path(tmp_dir) / "demos", ec);
  if (ec) throw DatasetError(tmp_dir + ": cannot create: " + ec.message());
  fs::create_directories(fs::path(tmp_dir) / "images");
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
    WriteTrajectoryCsv((fs::path(tmp_dir) / demo_file).string(), nominal, task.ExpertDemo(nominal));
    ++summary.demos;
    json observations = json::array();
    for (int k = 0; k < req.observations_per_region; ++k) {
      const uint64_t seed = req.seed * 1000003ull + static_cast<uint64_t>(k);
      const Scene scene = task.SampleScene(req.split, r, req.round, seed);
      std::snprintf(name, sizeof name, "images/r%02d_round%d_%03d.png", r, req.round, k);
      WriteImageAtomically((fs::path(tmp_dir) / name).string(), task.RenderObservation(scene));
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
  WriteFileAtomically((fs::path(tmp_dir) / "dataset.json").string(), doc.dump(2) + "\n");
  // Swap: the old dataset moves aside, the new one into place, the old one goes.
  const std::string old_dir = final_dir + ".old-" + std::to_string(::getpid());
  const bool had_old = fs::exists(final_dir, ec);
  if (had_old) fs::rename(final_dir, old_dir);
  fs::rename(tmp_dir, final_dir);
  if (had_old) fs::remove_all(old_dir, ec);
  return summary;
}

}  // namespace hndp::trainer
