// Writing through the H-NDP loop: the global policy must write digits in
// handwriting it never saw. Its pretraining and extra observations are other
// people's digits (not the demonstrator's templates), and a small run must
// generalise to held-out writers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "hndp/trainer/dataset.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/writing/digit_photo.h"
#include "hndp/trainer/writing/font_digits.h"
#include "hndp/trainer/writing/mnist_digits.h"
#include "image_compare.h"
#include "mnist_cache.h"
#include "scratch_dir.h"

namespace hndp::trainer::driver {
namespace {

using hndp::test::MeanAbsDiff;

TEST(WritingInputs, PretrainingAndWriterObservationsAreOtherPeoplesDigits) {
  HNDP_REQUIRE_MNIST_CACHE();
  const std::unique_ptr<Task> task = MakeTask("write");
  const SimImageSource images(*task);
  TrainConfig c = BudgetPreset("small");
  c.obs_per_region = 1;
  c.writer_obs = 3;
  c.pretrain_scenes = 20;
  const TrainingInputs in = InputsFromTask(*task, c, 1);
  EXPECT_DOUBLE_EQ(in.state.config.lr, 3e-5);  // the writing rate, resolved for the run
  ASSERT_EQ(in.state.observations.size(), 10u * (1 + 3));
  for (int digit = 0; digit < 10; ++digit) {
    std::vector<const Observation*> own, others;
    for (const Observation& o : in.state.observations)
      if (o.region == digit) (o.round == 0 ? own : others).push_back(&o);
    ASSERT_EQ(own.size(), 1u);
    ASSERT_EQ(others.size(), 3u);
    const cv::Mat demonstrator = images.Load(*own[0]);
    for (const Observation* o : others) {
      EXPECT_EQ(o->expert, own[0]->expert);  // learns the digit's own expert
      EXPECT_EQ(o->label, digit);
      EXPECT_GT(MeanAbsDiff(images.Load(*o), demonstrator), 10.0) << "digit " << digit;
    }
    EXPECT_GT(MeanAbsDiff(images.Load(*others[0]), images.Load(*others[1])), 3.0);  // two writers
  }
  ASSERT_EQ(in.pretrain.size(), 20u);
  // Scored on every held-out real digit, as it is (no photo nuisance).
  ASSERT_EQ(in.pretrain_check.size(), 10u * writing::kMnistHeldOut);
  std::array<int, 10> seen{};
  for (const Observation& o : in.pretrain_check) {
    const int k = seen[size_t(o.label)]++;
    if (k % 33 != 0) continue;
    const cv::Mat real =
        writing::MnistObservation(writing::CachedMnistDigits().HeldOut(o.label, k));
    EXPECT_EQ(MeanAbsDiff(images.Load(o), real), 0.0) << "digit " << o.label << ", held-out " << k;
  }
  for (int d = 0; d < 10; ++d) EXPECT_EQ(seen[size_t(d)], writing::kMnistHeldOut);
  for (const Observation& o : in.pretrain) {
    ASSERT_GE(o.label, 0);
    const Observation* own = nullptr;
    for (const Observation& x : in.state.observations)
      if (x.region == o.label && x.round == 0) own = &x;
    ASSERT_NE(own, nullptr);
    EXPECT_GT(MeanAbsDiff(images.Load(o), images.Load(*own)), 10.0);
  }
  // Tabletop tasks have no writers: writer_obs adds nothing, the rate is lr.
  const std::unique_ptr<Task> scoop = MakeTask("scoop");
  const TrainingInputs s = InputsFromTask(*scoop, c, 1);
  EXPECT_EQ(s.state.observations.size(), size_t(scoop->RegionCount(Split::kTrain)));
  EXPECT_DOUBLE_EQ(s.state.config.lr, 3e-4);
}

// Real handwriting replaces most of the generator's: a share real_digits of
// the pretraining digits and writer observations are real (rounds above the
// generator's 1000 in the pretraining stream), each a digit of the training
// part; a user's folder replaces or joins MNIST.
TEST(WritingInputs, RealDigitsAreTheConfiguredShareAndComeFromTheGivenSources) {
  HNDP_REQUIRE_MNIST_CACHE();
  const std::unique_ptr<Task> task = MakeTask("write");
  const SimImageSource images(*task);
  TrainConfig c = BudgetPreset("small");
  c.obs_per_region = 1;
  c.writer_obs = 20;
  c.pretrain_scenes = 400;
  auto real_share = [](const std::vector<Observation>& v) {
    int real = 0, n = 0;
    for (const Observation& o : v)
      if (o.round >= 1000) real += o.round > 1000, ++n;
    return double(real) / n;
  };
  const TrainingInputs mixed = InputsFromTask(*task, c, 1);
  EXPECT_NEAR(real_share(mixed.pretrain), 0.75, 0.06);
  EXPECT_NEAR(real_share(mixed.state.observations), 0.75, 0.08);
  c.real_digits = 0;  // the generator only, as before real digits
  const TrainingInputs gen = InputsFromTask(*task, c, 1);
  EXPECT_EQ(real_share(gen.pretrain), 0.0);
  EXPECT_EQ(real_share(gen.state.observations), 0.0);

  // A user's folder alone: every real digit is one of its images.
  const hndp::test::ScratchDir scratch("hndp_user_digits");
  for (int d = 0; d < 10; ++d)
    ASSERT_TRUE(
        cv::imwrite(scratch / (std::to_string(d) + "_mine.png"), writing::FontDigitPhoto(d, 1, 7)));
  c.real_digits = 1;
  c.pretrain_digits = {scratch.path()};
  c.pretrain_scenes = 20;
  const TrainingInputs user = InputsFromTask(*task, c, 1);
  for (const Observation& o : user.pretrain) {
    ASSERT_EQ(o.image, scratch / (std::to_string(o.label) + "_mine.png"));
    EXPECT_EQ(MeanAbsDiff(images.Load(o), writing::LoadDigitObservation(o.image)), 0.0);
    const FileImageSource files(&images);  // as `hndp train` reads them
    EXPECT_EQ(MeanAbsDiff(files.Load(o), writing::LoadDigitObservation(o.image)), 0.0);
  }
  // With MNIST: both sources.
  c.pretrain_digits = {"mnist", scratch.path()};
  c.pretrain_scenes = 200;
  const TrainingInputs both = InputsFromTask(*task, c, 1);
  int from_files = 0;
  for (const Observation& o : both.pretrain) from_files += !o.image.empty();
  EXPECT_GT(from_files, 60);
  EXPECT_LT(from_files, 140);
  // A folder without a 3, and no MNIST.
  std::filesystem::remove(scratch / "3_mine.png");
  c.pretrain_digits = {scratch.path()};
  try {
    InputsFromTask(*task, c, 1);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "pretrain digits: no image of digit 3 in the folders given (every digit needs "
                 "one, or add mnist)");
  }
}

// A robot's writing dataset is named by its cell, not "write": its digit
// labels alone make the trunk learn digits (the board does not move, so
// object regression would learn nothing) and set the writing presets.
TEST(WritingInputs, DatasetWithDigitLabelsTrainsAsWritingWhateverItsName) {
  const std::unique_ptr<Task> task = MakeTask("write");
  const hndp::test::ScratchDir scratch("hndp_board_digits");
  const std::string dir = scratch / "dataset";
  DatasetRequest request;
  request.observations_per_region = 2;
  WriteSimulatedDataset(*task, request, dir);
  Dataset ds = LoadDataset(dir);
  ds.task_name = "board_digits";
  TrainConfig c = BudgetPreset("tiny");
  c.pretrain_epochs = 30;
  c.epochs = 1;
  const TrainingInputs in = InputsFromDataset(ds, c, 1);
  const size_t n = 2 * in.state.region_names.size();  // every observation is labelled
  ASSERT_EQ(in.pretrain.size(), n);
  // Writing's rates and alpha = 1, as for --task write (the tiny preset's
  // tabletop ones differ: 3e-3 / 0.25 / 0.5).
  EXPECT_DOUBLE_EQ(in.state.config.lr, 5e-5);
  EXPECT_DOUBLE_EQ(in.state.config.refine_lr, 1.0);
  EXPECT_DOUBLE_EQ(in.state.alpha, 1.0);
  const FileImageSource images;
  HndpTrainer t(in, &images);
  std::vector<std::string> lines;
  RunOptions o;
  o.log = [&](const std::string& l) { lines.push_back(l); };
  EXPECT_FALSE(t.Run([](int) -> RoundExecutor* { return nullptr; }, o));  // model 0 only
  ASSERT_FALSE(lines.empty());
  const std::string head = "pretrain: " + std::to_string(n) + " images, 30 epochs, cross-entropy";
  EXPECT_EQ(lines[0].rfind(head, 0), 0u) << lines[0];
  // No held-out images in a dataset: the score is on the training images.
  const std::string score = std::to_string(n) + " of its training digits (none held out): ";
  const size_t at = lines[0].find(score);
  ASSERT_NE(at, std::string::npos) << lines[0];
  double classified = -1;
  ASSERT_EQ(std::sscanf(lines[0].c_str() + at + score.size(), "%lf%%", &classified), 1);
  EXPECT_GE(classified, 90.0) << lines[0];
  std::printf("%s\n", lines[0].c_str());
}

// Two rounds of the small budget (under two minutes on 2 cores). With the
// trunk pretrained on the demonstrator's own 10 digits this wrote 0-1 of 10
// held-out digits; what it must show is that other writers' digits are read.
TEST(WritingLoop, SmallBudgetWritesDigitsOfWritersItNeverSaw) {
  HNDP_REQUIRE_MNIST_CACHE();
  const std::unique_ptr<Task> task = MakeTask("write");
  const SimImageSource images(*task);
  SimExecutor sim(*task);
  TrainConfig c = BudgetPreset("small");
  c.rounds = 2;
  // The writing defaults before real handwriting's 3000 pretraining digits
  // and 150 writer_obs (docs/WRITING.md): a third of the time.
  c.pretrain_scenes = 1000;
  c.writer_obs = 60;
  c.given.insert({"pretrain_scenes", "writer_obs"});
  HndpTrainer trainer(InputsFromTask(*task, c, 1), &images);
  std::vector<std::string> lines;
  RunOptions o;
  o.log = [&](const std::string& l) { lines.push_back(l); };
  ASSERT_TRUE(trainer.Run([&](int) -> RoundExecutor* { return &sim; }, o));
  ASSERT_FALSE(lines.empty());
  double classified = -1;
  const size_t at = lines[0].find("held-out digits: ");
  ASSERT_NE(at, std::string::npos) << lines[0];
  ASSERT_EQ(std::sscanf(lines[0].c_str() + at, "held-out digits: %lf%%", &classified), 1);
  EXPECT_GE(classified, 90.0) << lines[0];
  const EvalResult held_out =
      EvaluateModel(*task, trainer.ModelBytes(), Split::kTest, 20, kHeldOutSeed);
  std::printf("held-out writers: %d/20 written\n", held_out.successes);
  EXPECT_GE(held_out.successes, 10) << "held-out writers: " << held_out.successes << "/20";
}

}  // namespace
}  // namespace hndp::trainer::driver
