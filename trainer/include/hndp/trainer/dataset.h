// Datasets (docs/FORMATS.md): a folder with dataset.json,
// demos as CSV (t,j1..jD) and observation images (PNG/JPEG). One writer for
// the simulated tasks (`hndp sim dataset`) and the one loader the trainer uses.
//
//   Dataset d = LoadDataset("data/scoop_train");       // throws DatasetError
//   for (const auto& r : d.regions) {
//     r.demo;                                          // Demo (demo_csv.h), 351 rows
//     for (const auto& o : r.observations) cv::Mat img = d.LoadImage(o);
//   }
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"
#include "hndp/robot.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer {

inline constexpr int kDatasetSchemaVersion = 1;

// Ceilings a dataset is checked against before any work (docs/FORMATS.md).
inline constexpr int kMaxDatasetRegions = 1000;
inline constexpr int kMaxObservationsPerRegion = 10000;
inline constexpr int kMaxTrajectoryPoints = 10000;

// A malformed dataset. The message is one line naming the item, e.g.
// "data/x/dataset.json: regions[2].observations[0].joint_state: expected 7 numbers, got 6".
struct DatasetError : hndp::InputError {
  using hndp::InputError::InputError;
};

struct DatasetObservation {
  std::string image;                // path relative to the dataset folder
  std::vector<double> joint_state;  // [dof] rad, the robot when the image was taken
  bool has_object = false;          // object pose known (simulated, or measured)
  ObjectPose object;
  int label = -1;  // writing: the digit shown
  int round = 0;
  uint64_t seed = 0;
  nlohmann::json extra = nlohmann::json::object();
};

struct DatasetRegion {
  int id = 0;
  std::string name;
  std::string demo_file;  // relative path of the demo CSV
  Demo demo;              // as read by ReadDemoCsv; first row t = 0 is the start state
  bool has_object = false;
  ObjectPose object;  // nominal object pose of the region
  int label = -1;
  std::vector<DatasetObservation> observations;
};

struct Dataset {
  std::string dir;
  int schema_version = 0;
  RobotModel robot;
  std::string robot_name;  // robot.name: the model trained on it carries it
  std::vector<std::string> joint_names;
  double control_period = kControlPeriod;          // [s]
  int trajectory_points = kDemoPoints;             // points after the start state
  std::string task_name;                           // "scoop", ... or a real-robot task name
  std::string split;                               // "train" | "test"
  ImageSpec image;                                 // size every observation image has
  nlohmann::json task = nlohmann::json::object();  // the task metadata as written
  std::vector<DatasetRegion> regions;

  // Decodes an observation image: CV_8UC3 RGB or CV_8UC1 per `image`.
  // Throws DatasetError naming the file if it is unreadable or mis-sized.
  cv::Mat LoadImage(const DatasetObservation& observation) const;
  std::string Path(const std::string& relative) const;  // dir / relative
};

// Reads and validates dataset.json, every demo CSV, and that every image
// file exists. Throws DatasetError (one line naming the item).
Dataset LoadDataset(const std::string& dir);

struct DatasetRequest {
  Split split = Split::kTrain;
  int observations_per_region = 1;
  int round = 0;
  uint64_t seed = 0;
};

struct DatasetSummary {
  int regions = 0, observations = 0, demos = 0;
};

// Writes a simulated dataset into `dir` (created if needed): per region the
// expert demo of the nominal scene and K observations of perturbed scenes
// (observation k uses scene seed = request.seed * 1000003 + k). Every file is
// written atomically; dataset.json last, so a folder without it is incomplete.
// The same request gives the same bytes.
DatasetSummary WriteSimulatedDataset(const Task& task, const DatasetRequest& request,
                                     const std::string& dir);

// Trajectory CSV helpers shared by `hndp sim`, `hndp eval` and the dataset:
// rows t = 0 (scene.start_q) then the trajectory's points at (k+1)*period.
void WriteTrajectoryCsv(const std::string& path, const Scene& scene,
                        const JointTrajectory& trajectory);
// Accepts 350 rows (t = 0.02..7.00) or 351 rows starting at t = 0, at the
// control period; throws FileFormatError naming the file otherwise.
JointTrajectory ReadTrajectoryCsv(const std::string& path, const Scene& scene);
JointTrajectory TrajectoryFromDemo(const Demo& demo);  // drops the t = 0 row if present

// PNG/JPEG by extension, RGB (or gray) in, written atomically.
void WriteImageAtomically(const std::string& path, const cv::Mat& rgb_or_gray);

// The robot as JSON (name, joint names, modified DH, flange, tool, limits) and
// back (RobotFromJson reads all but the name and joint names).
nlohmann::json RobotToJson(const RobotModel& robot, const std::string& name);
RobotModel RobotFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace hndp::trainer
