#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "hndp/deploy/image_io.h"
#include "hndp/deploy/replay.h"
#include "hndp/io/error.h"
#include "hndp/kinematics.h"
#include "hndp/model_builder.h"
#include "scratch_dir.h"

namespace {

using hndp::deploy::ReplayRun;
using hndp::deploy::RunResult;

// A small random model, one scene, and a recording of one run made from it
// by AppendRun: the run's trajectory is what the model infers.
class ReplayVerdict : public ::testing::Test {
 protected:
  void SetUp() override {
    hndp::ModelSpec spec = hndp::SmallModelSpec(hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 5);
    ASSERT_TRUE(hndp::WriteModelFile(spec, dir_ / "m.hndp").ok());
    model_ = std::make_shared<hndp::Model>();
    ASSERT_TRUE(hndp::Model::Load((dir_ / "m.hndp").c_str(), model_.get()).ok());
    ASSERT_TRUE(hndp::Policy::Create(model_, &policy_).ok());

    image_.width = 32;
    image_.height = 24;
    image_.channels = 3;
    for (int i = 0; i < 32 * 24 * 3; ++i) image_.pixels.push_back(uint8_t(i * 7 % 251));
    for (int j = 0; j < model_->dof(); ++j) {
      joints_.push_back(model_->joint_name(j));
      q0_.push_back(hndp::kPandaHome[j]);
    }
    hndp::TrajectoryView t;
    ASSERT_TRUE(policy_->Infer(image_.view(), {q0_.data(), nullptr, model_->dof()}, &t).ok());
    run_.q = q0_;
    run_.dof = t.dof;
    run_.points = t.points;
    run_.period = t.period;
    run_.trajectory.assign(t.position, t.position + size_t(t.points) * size_t(t.dof));
    run_.image_width = image_.width;
    run_.image_height = image_.height;
    run_.image_channels = 3;
    run_.model_name = model_->name();
    run_.model_hash = model_->content_hash();
    run_.safety_ok = true;
    run_.stream_state = "done";
    run_.approved = true;
    run_.bus = "sim";
  }

  // Records `run` into a fresh recording and reads it back.
  hndp::Recording Record(const hndp::RecordedRun& run) {
    const std::string dir = dir_ / ("rec" + std::to_string(++recordings_));
    std::vector<uint8_t> png;
    std::string error;
    EXPECT_TRUE(hndp::deploy::EncodePng(image_, &png, &error)) << error;
    hndp::RecordingHeader header;
    header.robot_name = model_->robot_name();
    header.joint_names = joints_;
    header.host = "test";
    hndp::RecordingError e = hndp::AppendRun(dir, header, run, png, nullptr);
    EXPECT_TRUE(e.ok()) << e.message;
    hndp::Recording rec;
    e = hndp::ReadRecording(dir, &rec);
    EXPECT_TRUE(e.ok()) << e.message;
    return rec;
  }

  RunResult Replay(const hndp::RecordedRun& run, hndp::deploy::ReplayOptions options = {}) {
    const hndp::Recording rec = Record(run);
    return ReplayRun(*model_, *policy_, rec, rec.runs.at(0), options);
  }

  hndp::test::ScratchDir dir_{"replay_verdict"};
  std::shared_ptr<hndp::Model> model_;
  std::unique_ptr<hndp::Policy> policy_;
  hndp::deploy::Image image_;
  std::vector<std::string> joints_;
  std::vector<double> q0_;
  hndp::RecordedRun run_;
  int recordings_ = 0;
};

TEST_F(ReplayVerdict, TheSameModelPassesWithNoDifference) {
  const RunResult r = Replay(run_);
  EXPECT_EQ(r.verdict, "PASS");
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(r.max_diff, 0.0);
  ASSERT_FALSE(r.details.empty());
  EXPECT_NE(r.details[0].find("safe, sim drives done"), std::string::npos) << r.details[0];
  EXPECT_EQ(r.id, "run-0001");
}

TEST_F(ReplayVerdict, ADifferenceOverTheToleranceFailsNamingJointAndPoint) {
  hndp::RecordedRun moved = run_;
  moved.trajectory[size_t(40) * size_t(run_.dof) + 3] += 0.002f;  // j4, point 40
  hndp::deploy::ReplayOptions options;
  options.stream = false;
  const RunResult r = Replay(moved, options);
  EXPECT_EQ(r.verdict, "FAIL");
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_NE(r.reasons[0].find("regression: 1 joint over 1e-03 rad"), std::string::npos)
      << r.reasons[0];
  EXPECT_EQ(r.max_joint, 3);
  EXPECT_EQ(r.max_point, 40);
  EXPECT_NEAR(r.max_diff, 0.002, 1e-6);

  options.tolerance = 0.01;  // the same run within a wider tolerance
  EXPECT_EQ(Replay(moved, options).verdict, "PASS");
}

TEST_F(ReplayVerdict, UnapprovedRunsAreSkippedAndReportedAsSkipped) {
  hndp::RecordedRun refused = run_;
  refused.approved = false;
  refused.stream_state = "not_streamed";
  const RunResult r = Replay(refused);
  EXPECT_EQ(r.verdict, "SKIP");
  ASSERT_FALSE(r.reasons.empty());
  EXPECT_EQ(r.reasons[0], "recorded run was not approved (safety ok, stream not_streamed)");

  const std::string xml = hndp::deploy::JunitXml("m<1>.hndp", {Replay(run_), r});
  EXPECT_NE(xml.find("tests=\"2\" failures=\"0\" skipped=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"replay m&lt;1&gt;.hndp\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<skipped message=\"recorded run was not approved"), std::string::npos);
}

TEST_F(ReplayVerdict, ARecordingOfOtherJointsIsBadInput) {
  joints_[0] = "shoulder";
  const hndp::Recording rec = Record(run_);
  EXPECT_THROW(ReplayRun(*model_, *policy_, rec, rec.runs.at(0), {}), hndp::InputError);
}

}  // namespace
