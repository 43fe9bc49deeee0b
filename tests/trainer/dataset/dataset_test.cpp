#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "hndp/kinematics.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/task.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace hndp::trainer;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string LoadError(const fs::path& dir) {
  try {
    LoadDataset(dir.string());
  } catch (const DatasetError& e) {
    return e.what();
  }
  return "(loaded)";
}

class DatasetFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<hndp::test::ScratchDir>("dataset_test");
    dir_ = Fresh("dataset_scoop_test");
    task_ = MakeTask("scoop").release();
    DatasetRequest req;
    req.split = Split::kTest;
    req.observations_per_region = 2;
    req.round = 1;
    req.seed = 9;
    summary_ = WriteSimulatedDataset(*task_, req, dir_.string());
  }
  static void TearDownTestSuite() {
    delete task_;
    scratch_.reset();
  }
  // A folder of this suite's scratch, removed with it.
  static fs::path Fresh(const std::string& name) { return fs::path(*scratch_ / name); }
  // A copy of the dataset to break.
  fs::path Copy(const std::string& name) {
    const fs::path p = Fresh(name);
    fs::copy(dir_, p, fs::copy_options::recursive);
    return p;
  }
  static inline std::unique_ptr<hndp::test::ScratchDir> scratch_;
  static fs::path dir_;
  static Task* task_;
  static DatasetSummary summary_;
};
fs::path DatasetFiles::dir_;
Task* DatasetFiles::task_ = nullptr;
DatasetSummary DatasetFiles::summary_;

TEST_F(DatasetFiles, RoundTripThroughTheLoader) {
  EXPECT_EQ(summary_.regions, 10);
  EXPECT_EQ(summary_.observations, 20);
  const Dataset d = LoadDataset(dir_.string());
  EXPECT_EQ(d.schema_version, kDatasetSchemaVersion);
  EXPECT_EQ(d.task_name, "scoop");
  EXPECT_EQ(d.split, "test");
  EXPECT_EQ(d.robot.dof, 7);
  EXPECT_EQ(d.robot_name, "franka_panda");
  EXPECT_DOUBLE_EQ(d.robot.limits[1].a_max, 7.5);
  EXPECT_DOUBLE_EQ(d.robot.tool.position[2], task_->Robot().tool.position[2]);
  EXPECT_DOUBLE_EQ(d.control_period, 0.02);
  ASSERT_EQ(d.regions.size(), 10u);
  for (int r = 0; r < 10; ++r) {
    const DatasetRegion& region = d.regions[r];
    EXPECT_EQ(region.id, r);
    // Demo: start row + 350 points, equal to the expert of the nominal scene.
    ASSERT_EQ(region.demo.rows(), 351);
    EXPECT_EQ(region.demo.t.front(), 0.0);
    EXPECT_NEAR(region.demo.t.back(), 7.0, 1e-9);
    const Scene nominal = task_->NominalScene(Split::kTest, r);
    const JointTrajectory expert = task_->ExpertDemo(nominal);
    const JointTrajectory loaded = TrajectoryFromDemo(region.demo);
    ASSERT_EQ(loaded.q.size(), expert.q.size());
    for (size_t i = 0; i < expert.q.size(); ++i) ASSERT_NEAR(loaded.q[i], expert.q[i], 1e-9);
    EXPECT_TRUE(task_->Judge(nominal, loaded).success);
    ASSERT_EQ(region.observations.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const DatasetObservation& o = region.observations[k];
      const Scene scene = task_->SampleScene(Split::kTest, r, 1, o.seed);
      EXPECT_EQ(o.round, 1);
      EXPECT_TRUE(o.has_object);
      EXPECT_DOUBLE_EQ(o.object.x, scene.object.x);
      EXPECT_DOUBLE_EQ(o.joint_state[3], hndp::kPandaHome[3]);
      const cv::Mat img = d.LoadImage(o);
      ASSERT_EQ(img.type(), CV_8UC3);
      // PNG is lossless: exactly what the renderer produced.
      EXPECT_EQ(cv::norm(img, task_->RenderObservation(scene), cv::NORM_INF), 0) << o.image;
    }
  }
}

TEST_F(DatasetFiles, SameRequestSameBytes) {
  const fs::path again = Fresh("dataset_scoop_again");
  DatasetRequest req;
  req.split = Split::kTest;
  req.observations_per_region = 2;
  req.round = 1;
  req.seed = 9;
  WriteSimulatedDataset(*task_, req, again.string());
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir_);
    EXPECT_EQ(Slurp(e.path()), Slurp(again / rel)) << rel;
  }
  // Another seed: other images, same demos.
  const fs::path other = Fresh("dataset_scoop_other");
  req.seed = 10;
  WriteSimulatedDataset(*task_, req, other.string());
  EXPECT_EQ(Slurp(dir_ / "demos/region_03.csv"), Slurp(other / "demos/region_03.csv"));
  EXPECT_NE(Slurp(dir_ / "dataset.json"), Slurp(other / "dataset.json"));
}

TEST_F(DatasetFiles, MissingImageIsNamed) {
  const fs::path d = Copy("dataset_missing_image");
  fs::remove(d / "images/r02_round1_001.png");
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() +
                              ": regions[2].observations[1].image: file "
                              "'images/r02_round1_001.png' not found");
}

TEST_F(DatasetFiles, WrongColumnCountInDemoIsNamed) {
  const fs::path d = Copy("dataset_bad_columns");
  std::string csv = Slurp(d / "demos/region_04.csv");
  const size_t line2 = csv.find('\n') + 1;
  const size_t end2 = csv.find('\n', line2);
  csv.replace(line2, end2 - line2, csv.substr(line2, csv.rfind(',', end2) - line2));  // drop j7
  Spit(d / "demos/region_04.csv", csv);
  const std::string err = LoadError(d);
  EXPECT_EQ(err.rfind((d / "dataset.json").string() + ": regions[4].demo: ", 0), 0u) << err;
  EXPECT_NE(err.find("region_04.csv:2"), std::string::npos) << err;
}

TEST_F(DatasetFiles, NanJointStateIsNamed) {
  const fs::path d = Copy("dataset_nan");
  std::string json = Slurp(d / "dataset.json");
  // nlohmann writes NaN as null; a hand-edited file may contain anything.
  const size_t at = json.find("\"joint_state\"");
  const size_t bracket = json.find('[', at);
  const size_t comma = json.find(',', bracket);
  json.replace(bracket + 1, comma - bracket - 1, "NaN");
  Spit(d / "dataset.json", json);
  const std::string err = LoadError(d);
  EXPECT_NE(err.find("invalid JSON"), std::string::npos) << err;
  // And as null (what a NaN becomes when written by a JSON library):
  json.replace(json.find("NaN"), 3, "null");
  Spit(d / "dataset.json", json);
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() +
                              ": regions[0].observations[0].joint_state[0]: expected a finite "
                              "number, got null");
}

TEST_F(DatasetFiles, BadJsonGivesLineAndColumn) {
  const fs::path d = Copy("dataset_bad_json");
  Spit(d / "dataset.json", "{\n  \"schema_version\": 1,\n  \"robot\": {,\n}\n");
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() + ":3:13: invalid JSON");
  fs::remove(d / "dataset.json");
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() + ": cannot open (not a dataset folder?)");
}

TEST_F(DatasetFiles, MissingFieldAndWrongSchemaVersionAreNamed) {
  const fs::path d = Copy("dataset_fields");
  nlohmann::json j = nlohmann::json::parse(Slurp(d / "dataset.json"));
  j["regions"][1].erase("demo");
  Spit(d / "dataset.json", j.dump());
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() + ": regions[1].demo: missing");
  j = nlohmann::json::parse(Slurp(d / "dataset.json"));
  j["regions"][0]["observations"][0]["label"] = 12;  // not a digit: no pretraining class
  Spit(d / "dataset.json", j.dump());
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() +
                              ": regions[0].observations[0].label: expected a digit 0..9, got 12");
  j = nlohmann::json::parse(Slurp(d / "dataset.json"));
  j["robot"].erase("name");
  Spit(d / "dataset.json", j.dump());
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() + ": robot.name: missing");
  j["schema_version"] = 7;
  Spit(d / "dataset.json", j.dump());
  EXPECT_EQ(LoadError(d), (d / "dataset.json").string() +
                              ": schema_version: 7 is not supported (this build reads 1)");
}

}  // namespace
