// `hndp eval --model` end to end: a bring-up model (random weights, it barely
// moves) must fail every held-out scooping scene for the judge's reasons, and
// the plots must be written; a broken model file is a one-line named error.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "run_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using Result = hndp::test::CommandResult;

Result RunHndp(const std::string& args) {
  return hndp::test::RunCommand(std::string(HNDP_EXE) + " " + args);
}

TEST(EvalCli, BringUpModelFailsEveryHeldOutScoopWithReasonsAndPlots) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string model = (dir / "m.hndp").string();
  ASSERT_EQ(RunHndp("model init --task scoop --seed 3 --out " + model).code, 0);

  const Result r = RunHndp("eval --task scoop --model " + model +
                           " --split test --trials 1 --plots " + (dir / "plots").string());
  ASSERT_EQ(r.code, 1) << r.out;  // any failed scene: exit 1 (docs/FORMATS.md)
  // 10 held-out bowl locations, one trial each; a model that holds still never scoops.
  EXPECT_NE(r.out.find("scoop test: 0/10 succeeded = 0% (95% CI 0-28%, Wilson)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAILURE - "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS jerk"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "plots" / "test-00-0_joints.png"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "test-09-0_outcome.png"));

  // Other scenes of the same locations on request; the default seed is the documented one.
  const Result again = RunHndp("eval --task scoop --model " + model +
                               " --split test --scene-seed 0 --plots " + (dir / "same").string());
  ASSERT_EQ(again.code, 1) << again.out;
  const Result other = RunHndp("eval --task scoop --model " + model +
                               " --split test --scene-seed 7 --plots " + (dir / "other").string());
  ASSERT_EQ(other.code, 1) << other.out;
  EXPECT_NE(other.out.find("scoop test, scene seed 7: 0/10 succeeded"), std::string::npos)
      << other.out;
  const std::string first =
      hndp::test::ReadFile((dir / "plots" / "test-04-0_outcome.png").string());
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(hndp::test::ReadFile((dir / "same" / "test-04-0_outcome.png").string()), first);
  EXPECT_NE(hndp::test::ReadFile((dir / "other" / "test-04-0_outcome.png").string()), first);
}

// The protocol's scene seeds: one scene per seed at location seed % 10, so
// seeds 0-9 are the scenes `--trials 1` has always drawn; per-location
// tallies; a list reaching into the validation seeds says so; typed lists are
// checked.
TEST(EvalCli, SceneSeedListsReportPerLocationAndKeepValidationApart) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_seeds";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string model = (dir / "m.hndp").string();
  ASSERT_EQ(RunHndp("model init --task scoop --seed 3 --out " + model).code, 0);
  const std::string eval = "eval --task scoop --model " + model;

  const Result old = RunHndp(eval + " --trials 1 --plots " + (dir / "old").string());
  const Result listed = RunHndp(eval + " --scene-seeds 0-9 --plots " + (dir / "listed").string());
  ASSERT_EQ(listed.code, 1) << listed.out;  // every scene fails
  EXPECT_NE(listed.out.find("test-07-0, scene seed 7: FAILURE - "), std::string::npos)
      << listed.out;
  EXPECT_NE(listed.out.find("scoop test, scene seeds 0-9: 0/10 succeeded = 0% (95% CI 0-28%"),
            std::string::npos)
      << listed.out;
  EXPECT_NE(listed.out.find("note: 10 of these scenes have validation seeds"), std::string::npos)
      << listed.out;
  for (const char* png : {"test-02-0_outcome.png", "test-09-0_joints.png"}) {
    const std::string a = hndp::test::ReadFile((dir / "old" / png).string());
    ASSERT_FALSE(a.empty()) << png;
    EXPECT_EQ(hndp::test::ReadFile((dir / "listed" / png).string()), a) << png;
  }
  EXPECT_EQ(old.out.find("note:"), std::string::npos) << old.out;

  // Twenty test seeds: two scenes at each location, none of them validation.
  const std::string csv = (dir / "scenes.csv").string();
  const Result fresh = RunHndp(eval + " --scene-seeds 100000-100019 --scenes-csv " + csv);
  ASSERT_EQ(fresh.code, 1) << fresh.out;
  EXPECT_NE(fresh.out.find("test-03-1, scene seed 100013: FAILURE"), std::string::npos)
      << fresh.out;
  EXPECT_NE(fresh.out.find("scoop test, scene seeds 100000-100019: 0/20 succeeded"),
            std::string::npos)
      << fresh.out;
  EXPECT_NE(fresh.out.find("per location: 00 0/2 (0-66%), 01 0/2 (0-66%),"), std::string::npos)
      << fresh.out;
  EXPECT_NE(fresh.out.find(", 09 0/2 (0-66%)\n"), std::string::npos) << fresh.out;
  EXPECT_EQ(fresh.out.find("note:"), std::string::npos) << fresh.out;
  // One row per scene after the header, the seed first.
  const std::string rows = hndp::test::ReadFile(csv);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 21) << rows;
  EXPECT_EQ(rows.rfind("seed,location,success,reason,", 0), 0u) << rows;
  EXPECT_NE(rows.find("\n100013,3,0,\""), std::string::npos) << rows;

  const struct {
    const char* flags;
    const char* error;
  } bad[] = {
      {" --scene-seeds 9-3", "hndp: error: --scene-seeds: range '9-3' runs backwards"},
      {" --scene-seeds 0-20000",
       "hndp: error: --scene-seeds: more than 10000 scenes (item '0-20000')"},
      {" --images . --scenes-csv x.csv",
       "hndp: error: --scenes-csv describes a --model's simulated scenes only"},
      {" --scene-seeds test --trials 2",
       "hndp: error: --scene-seeds lists the scenes; it does not take --trials or --scene-seed"},
  };
  for (const auto& b : bad) {
    const Result r = RunHndp(eval + b.flags);
    EXPECT_EQ(r.code, 2) << b.flags << r.out;
    EXPECT_NE(r.out.find(b.error), std::string::npos) << b.flags << r.out;
  }
}

// Recorded trajectories are judged on the scenes `eval --model` names the same
// way. The model's own trajectory for the printed scene (sim render + infer)
// gives the same verdict and byte-identical plots as `eval --model`, on the
// default scenes and on --scene-seed 7; the expert's demos of the printed
// scenes all succeed.
TEST(EvalCli, TrajectoriesAreJudgedOnTheScenesEvalModelNames) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_trajectories";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string model = (dir / "m.hndp").string();
  ASSERT_EQ(RunHndp("model init --task scoop --seed 3 --out " + model).code, 0);
  const std::string home = "0,-0.785398163,0,-2.35619449,0,1.570796327,0.785398163";
  for (const int scene_seed : {0, 7}) {
    const fs::path run = dir / ("seed" + std::to_string(scene_seed));
    fs::create_directories(run / "traj");
    const std::string seed = std::to_string(scene_seed * 7919 + 3);  // trial 0, region 3 of 10
    const std::string image = (run / "scene.png").string();
    ASSERT_EQ(RunHndp("sim render --task scoop --split test --region 3 --seed " + seed + " --out " +
                      image)
                  .code,
              0);
    const std::string csv = (run / "traj" / "test-03-0.csv").string();
    ASSERT_EQ(RunHndp("infer --model " + model + " --image " + image + " --joints " + home +
                      " --out " + csv)
                  .code,
              0);
    for (int r = 0; r < 10; ++r)  // the other regions: any trajectory, they are not compared
      if (r != 3) fs::copy_file(csv, run / "traj" / ("test-0" + std::to_string(r) + "-0.csv"));
    const std::string flags = " --split test --scene-seed " + std::to_string(scene_seed);
    const Result traj = RunHndp("eval --task scoop" + flags + " --trajectories " +
                                (run / "traj").string() + " --plots " + (run / "t").string());
    EXPECT_EQ(traj.code, 1) << traj.out;  // a bring-up model never scoops
    EXPECT_NE(traj.out.find("test-03-0.csv, scene seed " + seed +
                            ": FAILURE - spoon never enters the bowl"),
              std::string::npos)
        << traj.out;
    const Result mod =
        RunHndp("eval --task scoop --model " + model + flags + " --plots " + (run / "m").string());
    ASSERT_EQ(mod.code, 1) << mod.out;  // never scoops either
    for (const char* plot : {"test-03-0_outcome.png", "test-03-0_joints.png"}) {
      const std::string expected = hndp::test::ReadFile((run / "m" / plot).string());
      ASSERT_FALSE(expected.empty()) << plot;
      EXPECT_EQ(hndp::test::ReadFile((run / "t" / plot).string()), expected)
          << plot << " of scene seed " << scene_seed;
    }
  }
  EXPECT_NE(hndp::test::ReadFile((dir / "seed0" / "t" / "test-03-0_outcome.png").string()),
            hndp::test::ReadFile((dir / "seed7" / "t" / "test-03-0_outcome.png").string()));

  const fs::path demos = dir / "demos";
  fs::create_directories(demos);
  for (int r = 0; r < 10; ++r) {
    const std::string name = "test-0" + std::to_string(r) + "-0.csv";
    ASSERT_EQ(RunHndp("sim demo --task scoop --split test --region " + std::to_string(r) +
                      " --seed " + std::to_string(r) + " --out " + (demos / name).string())
                  .code,
              0);
  }
  const Result expert = RunHndp("eval --task scoop --split test --trajectories " + demos.string());
  EXPECT_EQ(expert.code, 0) << expert.out;
  EXPECT_NE(expert.out.find("scoop test: 10/10 succeeded"), std::string::npos) << expert.out;
}

TEST(EvalCli, BrokenModelIsANamedError) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_bad";
  fs::create_directories(dir);
  const std::string model = (dir / "bad.hndp").string();
  std::ofstream(model, std::ios::binary) << "not a model at all";
  const Result r = RunHndp("eval --task scoop --model " + model + " --split test");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("hndp: error: " + model + ": wrong_identifier: not an hndp model"),
            std::string::npos)
      << r.out;
}

// A writing model (100x100 grey) on scooping's camera (224x224 RGB): the
// runtime's refusal once, and the task the model was made for.
TEST(EvalCli, ModelOfAnotherTaskSaysWhichTaskItWasTrainedFor) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_other_task";
  fs::create_directories(dir);
  const std::string model = (dir / "w.hndp").string();
  ASSERT_EQ(RunHndp("model init --task write --seed 3 --out " + model).code, 0);
  const Result r = RunHndp("eval --task scoop --model " + model + " --split test --trials 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("hndp: error: " + model +
                       ": infer: image has 3 channels, the model expects 1 (gray8) (the model was "
                       "trained for task 'write', --task is 'scoop')\n"),
            std::string::npos)
      << r.out;
}

// A folder of outside digit images: each is run and judged against the digit
// its name gives; unlabelled files and other tasks are named errors.
TEST(EvalCli, ImagesFolderIsJudgedPerImage) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_images";
  fs::remove_all(dir);
  fs::create_directories(dir / "images" / "4");
  const std::string model = (dir / "w.hndp").string();
  ASSERT_EQ(RunHndp("model init --task write --seed 3 --out " + model).code, 0);
  // A digit-like blob is enough: a bring-up model holds still whatever it sees.
  std::string img = "P2\n12 12\n255\n";
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) img += (r > 2 && r < 9 && c > 4 && c < 7) ? "20 " : "220 ";
  std::ofstream(dir / "images" / "4" / "board.pgm") << img;
  std::ofstream(dir / "images" / "7_scan.pgm") << img;
  const std::string images = (dir / "images").string();

  const Result r = RunHndp("eval --task write --model " + model + " --images " + images +
                           " --plots " + (dir / "plots").string());
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("4/board.pgm: FAILURE - "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("7_scan.pgm: FAILURE - "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("write images: 0/2 succeeded = 0% (95% CI 0-66%, Wilson)"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(dir / "plots" / "4_board_outcome.png"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "7_scan_joints.png"));

  std::ofstream(dir / "images" / "scan.pgm") << img;
  const Result bad = RunHndp("eval --task write --model " + model + " --images " + images);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("hndp: error: --images: " + images +
                         "/scan.pgm: cannot tell which digit it shows"),
            std::string::npos)
      << bad.out;
  fs::remove(dir / "images" / "scan.pgm");
  std::string blank_img = "P2\n12 12\n255\n";
  for (int i = 0; i < 144; ++i) blank_img += "200 ";
  std::ofstream(dir / "images" / "5_blank.pgm") << blank_img;
  const Result blank = RunHndp("eval --task write --model " + model + " --images " + images);
  EXPECT_EQ(blank.code, 2);
  EXPECT_NE(blank.out.find("--images: " + images + "/5_blank.pgm: no digit in the image"),
            std::string::npos)
      << blank.out;
  const Result seeded =
      RunHndp("eval --task write --model " + model + " --images " + images + " --scene-seed 7");
  EXPECT_EQ(seeded.code, 2);
  EXPECT_NE(seeded.out.find("--scene-seed draws simulated scenes; --images are the scenes"),
            std::string::npos)
      << seeded.out;
  const Result scoop = RunHndp("eval --task scoop --model " + model + " --images " + images);
  EXPECT_EQ(scoop.code, 2);
  EXPECT_NE(scoop.out.find("scoop: scenes from outside images need"), std::string::npos)
      << scoop.out;
}

// `hndp sim digit-photos` writes the labelled folder `eval --images` reads.
TEST(EvalCli, DigitPhotosFeedEvalImages) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_photos";
  fs::remove_all(dir);
  const Result sim = RunHndp("sim digit-photos --out " + (dir / "photos").string());
  ASSERT_EQ(sim.code, 0) << sim.out;
  EXPECT_NE(sim.out.find("160 digit photos (10 digits x 16 font styles x 1)"), std::string::npos)
      << sim.out;
  EXPECT_TRUE(fs::exists(dir / "photos" / "9" / "script-complex-it-0.png"));
  const std::string model = (dir / "w.hndp").string();
  ASSERT_EQ(RunHndp("model init --task write --seed 3 --out " + model).code, 0);
  const Result r =
      RunHndp("eval --task write --model " + model + " --images " + (dir / "photos").string());
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("9/script-complex-it-0.png: FAILURE - "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("write images: 0/160 succeeded"), std::string::npos) << r.out;
}

// A shaky expert (j2 +-1 mrad every step) is refused for its acceleration;
// --ignore-rate-limits judges the motion instead and counts what it let through.
TEST(EvalCli, IgnoreRateLimitsJudgesTheMotionAndSaysWhatItLetThrough) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_rate_limits";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int r = 0; r < 10; ++r) {
    const fs::path demo = dir / "demo.csv";
    ASSERT_EQ(RunHndp("sim demo --task scoop --split test --region " + std::to_string(r) +
                      " --seed " + std::to_string(r) + " --out " + demo.string())
                  .code,
              0);
    std::ifstream in(demo);
    std::ofstream out(dir / ("test-0" + std::to_string(r) + "-0.csv"));
    std::string line;
    for (int row = -1; std::getline(in, line); ++row) {  // header, t = 0, then the points
      if (row >= 1) {
        const size_t a = line.find(',', line.find(',') + 1), b = line.find(',', a + 1);
        const double j2 = std::stod(line.substr(a + 1, b - a - 1)) + (row % 2 ? 1e-3 : -1e-3);
        char value[32];
        std::snprintf(value, sizeof value, "%.9f", j2);
        line = line.substr(0, a + 1) + value + line.substr(b);
      }
      out << line << "\n";
    }
    out.close();
    fs::remove(demo);
  }
  const std::string args = "eval --task scoop --split test --trajectories " + dir.string();
  const Result strict = RunHndp(args);
  EXPECT_EQ(strict.code, 1) << strict.out;
  EXPECT_NE(strict.out.find("scoop test: 0/10 succeeded"), std::string::npos) << strict.out;
  EXPECT_NE(strict.out.find("10 x rejected by the joint-limit check: j..."), std::string::npos)
      << strict.out;
  EXPECT_NE(strict.out.find("test-04-0.csv, scene seed 4: FAILURE - rejected by the "
                            "joint-limit check: j2 acceleration"),
            std::string::npos)
      << strict.out;
  EXPECT_EQ(strict.out.find("rate-limit check off"), std::string::npos) << strict.out;
  const Result loose = RunHndp(args + " --ignore-rate-limits");
  EXPECT_EQ(loose.code, 0) << loose.out;
  EXPECT_NE(loose.out.find("scoop test: 10/10 succeeded"), std::string::npos) << loose.out;
  EXPECT_NE(loose.out.find("rate-limit check off: 10/10 trajectories exceed a velocity, "
                           "acceleration or jerk limit (10 of them succeeded); the runtime and "
                           "the bridge refuse them"),
            std::string::npos)
      << loose.out;
}

TEST(EvalCli, ModelAndTrajectoriesAreExclusive) {
  const Result r = RunHndp("eval --task scoop --model a.hndp --trajectories d");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("either --model or --trajectories"), std::string::npos) << r.out;
}

}  // namespace
