// The H-NDP loop on the simulated scooping task at a very small budget:
// determinism, exact resume, the refinement actually pulling local and global
// together, and the robot's round-based path (recordings + labels).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hndp/model.h"
#include "hndp/recording.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/task.h"
#include "scratch_dir.h"

namespace hndp::trainer::driver {
namespace {

namespace fs = std::filesystem;

TrainConfig TestConfig() {
  TrainConfig c = BudgetPreset("tiny");
  c.regions = 3;
  c.rounds = 3;
  c.epochs = 2;
  c.batch = 2;
  c.image = 24;
  c.convs = {{8, 5, 2, 0}, {8, 3, 1, 0}};
  c.hidden = {16};
  c.n_basis = 10;
  c.obs_per_region = 2;
  c.pretrain_scenes = 6;
  c.pretrain_epochs = 1;
  c.threads = 2;
  return c;
}

struct Fixture {
  std::unique_ptr<Task> task = MakeTask("scoop");
  SimImageSource images{*task};
  SimExecutor sim{*task};
  std::unique_ptr<HndpTrainer> Fresh(const TrainConfig& c, uint64_t seed) {
    return std::make_unique<HndpTrainer>(InputsFromTask(*task, c, seed), &images);
  }
  std::unique_ptr<HndpTrainer> Resume(const std::string& path, const TrainConfig& c,
                                      uint64_t seed) {
    return HndpTrainer::Resume(path, InputsFromTask(*task, c, seed), &images);
  }
  std::function<RoundExecutor*(int)> Sim() {
    return [this](int) -> RoundExecutor* { return &sim; };
  }
};

std::string TempPath(const std::string& name) {
  static const hndp::test::ScratchDir dir("hndp_driver");  // removed at exit
  fs::remove_all(dir / name);
  return dir / name;
}

TEST(HndpLoop, SameInputsAndSeedGiveIdenticalModelBytes) {
  Fixture f;
  const TrainConfig c = TestConfig();
  auto a = f.Fresh(c, 7);
  ASSERT_TRUE(a->Run(f.Sim(), {}));
  auto b = f.Fresh(c, 7);
  ASSERT_TRUE(b->Run(f.Sim(), {}));
  EXPECT_EQ(a->ModelBytes(), b->ModelBytes());
  // The model names the task's robot (hndp inspect, recordings made with it).
  const std::vector<uint8_t> bytes = a->ModelBytes();
  hndp::Model model;
  ASSERT_TRUE(hndp::Model::LoadBytes(bytes.data(), bytes.size(), &model).ok());
  EXPECT_STREQ(model.robot_name(), "franka_panda");
  TrainConfig one = c;
  one.rounds = 1;
  auto d = f.Fresh(one, 8);
  ASSERT_TRUE(d->Run(f.Sim(), {}));
  EXPECT_NE(a->ModelBytes(), d->ModelBytes());
}

TEST(HndpLoop, ResumeAfterInterruptionsGivesTheUninterruptedBytes) {
  Fixture f;
  const TrainConfig c = TestConfig();
  auto whole = f.Fresh(c, 3);
  ASSERT_TRUE(whole->Run(f.Sim(), {}));
  const std::vector<uint8_t> expected = whole->ModelBytes();

  const std::string dir = TempPath("resume");
  fs::create_directories(dir);
  RunOptions o;
  o.checkpoint_path = dir + "/train.ckpt";
  o.max_epochs = 2;  // stops inside pretraining, inside rounds and at round boundaries
  auto first = f.Fresh(c, 3);
  ASSERT_FALSE(first->Run(f.Sim(), o));
  int pieces = 1;
  for (;;) {
    auto t = f.Resume(o.checkpoint_path, c, 3);
    ++pieces;
    if (t->Run(f.Sim(), o)) {
      EXPECT_EQ(t->ModelBytes(), expected);
      break;
    }
    ASSERT_LT(pieces, 50);
  }
  EXPECT_GE(pieces, 3);
  // A checkpoint of another config is refused.
  TrainConfig other = c;
  other.epochs = 3;
  EXPECT_THROW(f.Resume(o.checkpoint_path, other, 3), std::runtime_error);
  // Writing's own settings are not read by scooping: its run continues.
  other = c;
  other.writer_obs += 3;
  other.pretrain_digits = {"digits/"};
  EXPECT_NO_THROW(f.Resume(o.checkpoint_path, other, 3));
  fs::remove_all(dir);
}

// A kept pretrained trunk stands in for pretraining bit-exactly, whatever the
// head or rounds of the run that kept it; other pretraining inputs are another
// trunk, and a damaged one is refused by name.
TEST(HndpLoop, KeptPretrainingGivesThePretrainedBytes) {
  Fixture f;
  const TrainConfig c = TestConfig();
  auto whole = f.Fresh(c, 3);
  ASSERT_TRUE(whole->Run(f.Sim(), {}));
  const std::vector<uint8_t> expected = whole->ModelBytes();

  const std::string dir = TempPath("pretrained");
  std::vector<std::string> log;
  RunOptions o;
  o.pretrained_dir = dir;
  o.log = [&](const std::string& l) { log.push_back(l); };
  TrainConfig vanilla = c;  // another head, one round
  vanilla.head = nn::HeadType::kVanilla;
  vanilla.rounds = 1;
  ASSERT_TRUE(f.Fresh(vanilla, 3)->Run(f.Sim(), o));
  auto files = [&] {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().string());
    std::sort(v.begin(), v.end());
    return v;
  };
  const std::vector<std::string> one = files();
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(fs::path(one[0]).filename().string().rfind("pretrain-", 0), 0u) << one[0];
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0].rfind("pretrain: 6 images, 1 epochs, position MSE", 0), 0u) << log[0];
  const std::string summary = log[0];

  log.clear();
  auto reused = f.Fresh(c, 3);
  ASSERT_TRUE(reused->Run(f.Sim(), o));
  EXPECT_EQ(reused->ModelBytes(), expected);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0], summary + " (kept in " + one[0] + ")");
  EXPECT_EQ(files(), one);

  // Another seed pretrains anew (and keeps a second trunk).
  ASSERT_TRUE(f.Fresh(c, 4)->Run(f.Sim(), o));
  EXPECT_EQ(files().size(), 2u);

  // A damaged trunk: the run stops, naming the file.
  {
    std::fstream damage(one[0], std::ios::in | std::ios::out | std::ios::binary);
    damage.seekg(200);
    const char b = char(damage.get() ^ 0xff);
    damage.seekp(200);
    damage.put(b);
  }
  try {
    f.Fresh(c, 3)->Run(f.Sim(), o);
    ADD_FAILURE() << "a damaged trunk was used";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(one[0] + ": ", 0), 0u) << e.what();
  }
  fs::remove_all(dir);
}

// Before any distillation step the policy is the mean local expert for every
// image (zero head weights, bias = mean DMP parameters; the DMP is linear in
// goal and weights), not a random DMP.
TEST(HndpLoop, UntrainedPolicyIsTheMeanLocalExpert) {
  Fixture f;
  TrainConfig c = TestConfig();
  c.rounds = 1;
  c.epochs = 0;
  auto t = f.Fresh(c, 3);
  ASSERT_TRUE(t->Run(f.Sim(), {}));
  const auto& experts = t->state().experts;
  ASSERT_EQ(experts.size(), 3u);
  std::vector<double> mean(experts[0].rollout.size(), 0.0);
  for (const auto& e : experts)
    for (size_t k = 0; k < mean.size(); ++k) mean[k] += e.rollout[k] / double(experts.size());
  RuntimePolicy policy(t->ModelBytes());
  for (int region : {0, 7}) {
    const Scene scene = f.task->SampleScene(Split::kTest, region, 0, 11);
    const JointTrajectory y = policy.Run(f.task->RenderObservation(scene), scene.start_q.data());
    ASSERT_EQ(y.q.size(), mean.size());
    double worst = 0, spread = 0;
    for (size_t k = 0; k < mean.size(); ++k) {
      worst = std::max(worst, std::abs(y.q[k] - mean[k]));
      spread = std::max(spread, std::abs(experts[0].rollout[k] - experts[2].rollout[k]));
    }
    EXPECT_LT(worst, 2e-3) << "region " << region;
    EXPECT_GT(spread, 0.05);  // the experts differ: the mean is not trivially any of them
  }
}

TEST(HndpLoop, RefinementPullsGlobalTowardsLocalAndLowersTheLoss) {
  Fixture f;
  TrainConfig c = TestConfig();
  c.rounds = 4;
  auto t = f.Fresh(c, 5);
  std::vector<std::string> lines;
  RunOptions o;
  o.log = [&](const std::string& l) { lines.push_back(l); };
  ASSERT_TRUE(t->Run(f.Sim(), o));
  const auto& h = t->state().history;
  ASSERT_EQ(h.size(), 4u);
  for (const auto& r : h) {
    EXPECT_EQ(r.judged, 3);
    EXPECT_GE(r.local_global_rms, 0);
    EXPECT_LT(r.local_rmse, 0.05);  // local DMPs (10 bases) reproduce the demos
  }
  EXPECT_LT(h.back().local_global_rms, h.front().local_global_rms);
  EXPECT_LT(h.back().l_bc, h.front().l_bc);
  EXPECT_EQ(h.back().observations, 3 * 2 * 4);  // 3 regions x 2 observations x 4 rounds
  ASSERT_EQ(lines.size(), 4u + 1u);             // pretrain + one summary per round
  EXPECT_NE(lines.back().find("round 4/4: local RMSE"), std::string::npos) << lines.back();
}

// The robot path: model 0 "runs on the robot" (we record what the runtime
// produced), an operator labels region 0 a success, and `--round 0` refines.
TEST(HndpLoop, RobotRoundFromRecordingsAndLabels) {
  Fixture f;
  TrainConfig c = TestConfig();
  c.obs_per_region = 1;
  auto t = f.Fresh(c, 11);
  EXPECT_FALSE(t->Run([](int) -> RoundExecutor* { return nullptr; }, {}));
  ASSERT_EQ(t->state().phase, TrainingPhase::kJudge);
  ASSERT_EQ(t->state().round, 0);
  const std::vector<uint8_t> model0 = t->ModelBytes();
  RuntimePolicy policy(model0);

  const std::string rec = TempPath("rec");
  RecordingHeader header;
  header.robot_name = "panda";
  for (int j = 0; j < 7; ++j) header.joint_names.push_back("j" + std::to_string(j + 1));
  std::vector<std::vector<double>> executed;
  for (int i = 0; i < 3; ++i) {
    const Scene s = f.task->SampleScene(Split::kTrain, i, 1, 99 + i);
    const cv::Mat img = f.task->RenderObservation(s);
    const JointTrajectory traj = policy.Run(img, s.start_q.data());
    executed.push_back(traj.q);
    RecordedRun run;
    run.started_utc = "2026-12-12T23:00:00.000Z";
    run.source = "test";
    run.image_width = img.cols, run.image_height = img.rows, run.image_channels = img.channels();
    run.q.assign(s.start_q.begin(), s.start_q.end());
    run.model_name = policy.model().name();
    run.model_hash = policy.model().content_hash();
    run.points = traj.points(), run.dof = traj.dof, run.period = traj.period;
    run.trajectory.assign(traj.q.begin(), traj.q.end());
    run.bus = "none";
    run.stream_state = "not_streamed";
    run.safety_ok = true;
    cv::Mat bgr;
    cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
    std::vector<uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", bgr, png));
    const RecordingError e = AppendRun(rec, header, run, png);
    ASSERT_TRUE(e.ok()) << e.message;
  }
  const std::string labels = TempPath("labels.csv");
  std::ofstream(labels) << "region,round,success\ntrain-00,0,1\ntrain-01,0,0\ntrain-02,0,no\n";
  const std::string bad = TempPath("bad.csv");
  std::ofstream(bad) << "region,round,success\ntrain-00,0,1\ntrain-07,0,1\n";
  {
    RecordingExecutor ex(rec, bad);
    EXPECT_THROW(
        {
          try {
            t->Run([&](int) -> RoundExecutor* { return &ex; }, {});
          } catch (const LabelsError& e) {
            EXPECT_EQ(std::string(e.what()).find(bad + ":3: unknown region 'train-07'"), 0u)
                << e.what();
            throw;
          }
        },
        LabelsError);
  }
  // One verdict per recorded run: a run labelled twice, or a run left without
  // a label, is the operator's mistake, named before anything is learned.
  const struct {
    const char* text;
    std::string want;
  } kInconsistent[] = {
      {"region,round,success,run\ntrain-00,0,1,run-0001\ntrain-01,0,1,run-0001\n"
       "train-02,0,1,run-0003\n",
       ":3: run 'run-0001' is already labelled at line 2"},
      {"region,round,success,run\ntrain-00,0,1,run-0001\ntrain-00,0,0,run-0001\n",
       ":3: run 'run-0001' is already labelled at line 2"},
      {"region,round,success\ntrain-00,0,1\ntrain-01,0,0\n",
       ": run 'run-0003' of " + rec + " has no label for round 0 (2 labels, 3 runs)"},
  };
  for (const auto& c : kInconsistent) {
    const std::string path = TempPath("inconsistent.csv");
    std::ofstream(path) << c.text;
    RecordingExecutor ex(rec, path);
    try {
      t->Run([&](int) -> RoundExecutor* { return &ex; }, {});
      ADD_FAILURE() << c.text;
    } catch (const LabelsError& e) {
      EXPECT_EQ(std::string(e.what()), path + c.want) << c.text;
    }
    ASSERT_EQ(t->state().round, 0);  // nothing learned
  }
  const std::vector<double> before = t->state().experts[0].rollout;
  RecordingExecutor ex(rec, labels);
  EXPECT_FALSE(t->Run([&](int r) -> RoundExecutor* { return r == 0 ? &ex : nullptr; }, {}));
  const TrainingState& s = t->state();
  EXPECT_EQ(s.round, 1);
  EXPECT_EQ(s.phase, TrainingPhase::kJudge);
  EXPECT_EQ(s.history[0].judged, 3);
  EXPECT_EQ(s.history[0].successes, 1);
  EXPECT_EQ(s.experts[0].a, 1.0);
  EXPECT_EQ(s.experts[1].a, 0.0);
  EXPECT_EQ(s.observations.size(), 3u + 3u);
  EXPECT_EQ(s.observations.back().image, rec + "/run-0003/image.png");
  // The successful region's local expert moved towards what the robot did.
  auto rms = [](const std::vector<double>& a, const std::vector<double>& b) {
    double q = 0;
    for (size_t k = 0; k < a.size(); ++k) q += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(q / a.size());
  };
  EXPECT_LT(rms(s.experts[0].rollout, executed[0]), rms(before, executed[0]));
  EXPECT_NE(t->ModelBytes(), model0);
  fs::remove_all(rec);
}

}  // namespace
}  // namespace hndp::trainer::driver
