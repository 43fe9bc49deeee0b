// `hndp eval --scenes-csv`: per scene its draw, verdict and the model's tool
// point against the expert's where the expert's goes lowest. The expert's
// own plan is 0 away; a plan for the cup moved 1 cm is 1 cm away, that way.
#include "hndp/trainer/driver/scene_diagnostics.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace hndp::trainer;
using namespace hndp::trainer::driver;

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.push_back(field), field.clear();
    else
      field += c;
  }
  out.push_back(field);
  return out;
}

TEST(SceneDiagnostics, ErrorAtTheExpertsLowestPointIsWhereTheModelWasOff) {
  const auto task = MakeTask("pour");
  const Scene scene = task->SampleScene(Split::kTest, 3, 0, 1003);
  std::vector<EvalTrial> trials(2);
  trials[0].scene = trials[1].scene = scene;
  trials[0].executed = task->ExpertDemo(scene);
  Scene moved = scene;
  moved.object.x += 0.01;  // a model that sees the cup 1 cm further away
  trials[1].executed = task->ExpertDemo(moved);
  const std::string csv = SceneDiagnosticsCsv(*task, JudgeTrials(*task, trials));

  std::stringstream ss(csv);
  std::string line;
  ASSERT_TRUE(std::getline(ss, line));
  const std::vector<std::string> header = Fields(line);
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name << " in " << line;
    return size_t(0);
  };
  std::vector<std::vector<std::string>> rows;
  while (std::getline(ss, line)) rows.push_back(Fields(line));
  ASSERT_EQ(rows.size(), 2u) << csv;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), header.size()) << csv;
    EXPECT_EQ(r[column("seed")], "1003");
    EXPECT_EQ(r[column("location")], "3");
    EXPECT_NEAR(std::atof(r[column("camera_roll")].c_str()), scene.perturbation.camera_rotate[0],
                1e-6);  // 5 significant digits
    // The expert's lip is lowest while it pours (3.4-4.9 s of its plan).
    const double t = std::atof(r[column("expert_low_t")].c_str());
    EXPECT_GT(t, 3.3);
    EXPECT_LT(t, 5.0);
  }
  EXPECT_EQ(rows[0][column("success")], "1");
  EXPECT_EQ(rows[0][column("reason")], "");
  for (const char* c : {"error_dx", "error_dy", "error_dz"})
    EXPECT_NEAR(std::atof(rows[0][column(c)].c_str()), 0, 1e-9) << c;
  EXPECT_NEAR(std::atof(rows[1][column("error_dx")].c_str()), 0.01, 0.001) << csv;
  EXPECT_NEAR(std::atof(rows[1][column("error_dy")].c_str()), 0, 0.001) << csv;
  EXPECT_NEAR(std::atof(rows[1][column("error_dz")].c_str()), 0, 0.001) << csv;
  EXPECT_NE(rows[0][column("pour_time_s")], "");  // the verdict's metrics follow
}

}  // namespace
