#include <gtest/gtest.h>

#include "hndp/trainer/driver/table1.h"
#include "hndp/trainer/driver/train_config.h"

namespace hndp::trainer::driver {
namespace {

const TaskKind kWrite{"write", true}, kPour{"pour", false};

std::string Error(const std::string& text) {
  try {
    ParseTrainConfig(nlohmann::json::parse(text), "cfg.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TrainConfig, PresetThenFields) {
  const TrainConfig c = ParseTrainConfig(
      nlohmann::json::parse(R"({"budget":"tiny","rounds":4,"alpha":1,"convs":[[8,5,2]]})"), "c");
  EXPECT_EQ(c.budget, "tiny");
  EXPECT_EQ(c.rounds, 4);
  EXPECT_EQ(c.image, BudgetPreset("tiny").image);
  EXPECT_DOUBLE_EQ(EffectiveAlpha(c), 1.0);
  ASSERT_EQ(c.convs.size(), 1u);
  EXPECT_EQ(c.convs[0].out_channels, 8);
  // The paper's alpha per task when not given, and beta = 0.1.
  const TrainConfig d = ParseTrainConfig(nlohmann::json::object(), "c");
  EXPECT_DOUBLE_EQ(EffectiveAlpha(ConfigForTask(d, kWrite)), 1.0);
  EXPECT_DOUBLE_EQ(EffectiveAlpha(ConfigForTask(d, kPour)), 0.5);
  EXPECT_DOUBLE_EQ(EffectiveAlpha(ConfigForTask(c, kWrite)), 1.0);  // given: 1 for every task
  EXPECT_DOUBLE_EQ(d.beta, 0.1);
  // Round trip.
  EXPECT_EQ(TrainConfigToJson(ParseTrainConfig(TrainConfigToJson(c), "c")), TrainConfigToJson(c));
  // As each task trains with it: writing at its own rate, the others without writer digits.
  const nlohmann::json write = TrainConfigForTaskJson(d, kWrite),
                       pour = TrainConfigForTaskJson(d, kPour);
  EXPECT_DOUBLE_EQ(write.at("lr").get<double>(), 3e-5);
  EXPECT_DOUBLE_EQ(pour.at("lr").get<double>(), BudgetPreset("small").lr);
  EXPECT_EQ(write.at("writer_obs"), 150);
  EXPECT_FALSE(pour.contains("writer_obs"));
  EXPECT_EQ(write.at("pretrain_digits"), nlohmann::json::array({"mnist"}));
  EXPECT_DOUBLE_EQ(write.at("real_digits").get<double>(), 0.75);
  EXPECT_FALSE(pour.contains("pretrain_digits"));  // other tasks' models are as before
  EXPECT_FALSE(pour.contains("real_digits"));
}

// The progress ETA's work: later rounds distil more observations.
TEST(TrainConfig, DistillImagesLeftCountsTheGrowingRounds) {
  const TrainConfig c = BudgetPreset("small");  // 5 rounds x 60 epochs, 4 new observations/region
  // Scooping, round 1 of 5 starting: 72, then 144, 216, 288, 360 observations.
  EXPECT_DOUBLE_EQ(DistillImagesLeft(c, 0, 0, 72, 18, 5), 60.0 * (72 + 144 + 216 + 288 + 360));
  EXPECT_DOUBLE_EQ(DistillImagesLeft(c, 4, 59, 360, 18, 5), 360.0);
  EXPECT_DOUBLE_EQ(DistillImagesLeft(c, 4, 60, 360, 18, 5), 0.0);
  // A robot round distils one round per call.
  EXPECT_DOUBLE_EQ(DistillImagesLeft(c, 1, 10, 144, 18, 2), 50.0 * 144);
}

TEST(TrainConfig, ErrorsNameTheField) {
  EXPECT_EQ(Error(R"({"rounds":0})"), "cfg.json: field 'rounds': must be in [1, 100], got 0");
  EXPECT_EQ(Error(R"({"n_basis":100000})"),
            "cfg.json: field 'n_basis': must be in [2, 500], got 100000");
  EXPECT_EQ(Error(R"({"epochs":1000000000000})"),
            "cfg.json: field 'epochs': must be in [0, 100000], got 1000000000000");
  EXPECT_EQ(Error(R"({"image":8})"),
            "cfg.json: field 'image': must be 0 (native) or in [16, 1024], got 8");
  EXPECT_EQ(Error(R"({"hidden":[0]})"),
            "cfg.json: field 'hidden': widths must be integers in [1, 4096], got 0");
  EXPECT_EQ(Error(R"({"robust_loss":"tukey:1"})"),
            "cfg.json: field 'robust_loss': robust loss 'tukey:1': expected none, huber:<scale> "
            "or cauchy:<scale>");
  EXPECT_EQ(Error(R"({"head":"mlp"})"), "cfg.json: field 'head': 'mlp' is not one of ndp, vanilla");
  EXPECT_EQ(Error(R"({"rouns":3})"), "cfg.json: unknown field 'rouns' (see docs/HNDP.md)");
  EXPECT_EQ(Error(R"({"lr_schedule":"step"})"),
            "cfg.json: field 'lr_schedule': 'step' is not one of cosine, constant");
  EXPECT_EQ(Error(R"({"refine_lr":0})"),
            "cfg.json: field 'refine_lr': must be in (0, 1000], got 0");
  EXPECT_EQ(Error(R"({"budget":"huge"})"),
            "cfg.json: field 'budget': 'huge' is not one of tiny, small, paper");
  EXPECT_EQ(Error(R"({"convs":[[8,5]]})"),
            "cfg.json: field 'convs[0]': expected [out_channels, kernel, stride], got [8,5]");
  EXPECT_EQ(Error(R"({"convs":[[8,5,9]]})"),
            "cfg.json: field 'convs[0]': stride must be in [1, 8], got 9");
}

TEST(TrainConfig, DistillLearningRateIsACosinePerRound) {
  TrainConfig c = BudgetPreset("small");
  c.lr = 2e-3;
  c.refine_lr = 0.25;
  c.epochs = 11;
  EXPECT_DOUBLE_EQ(DistillLearningRate(c, 0, 0), 2e-3);
  EXPECT_NEAR(DistillLearningRate(c, 0, 5), 0.5 * (2e-3 + 1e-4), 1e-12);  // half-way
  EXPECT_NEAR(DistillLearningRate(c, 0, 10), 1e-4, 1e-12);                // lr / 20
  EXPECT_DOUBLE_EQ(DistillLearningRate(c, 3, 0), 5e-4);                   // fine-tuning peak
  EXPECT_NEAR(DistillLearningRate(c, 3, 10), 1e-4, 1e-12);
  for (int e = 1; e < c.epochs; ++e)
    EXPECT_LT(DistillLearningRate(c, 0, e), DistillLearningRate(c, 0, e - 1)) << e;
  c.lr_schedule = "constant";
  EXPECT_DOUBLE_EQ(DistillLearningRate(c, 0, 10), 2e-3);
  EXPECT_DOUBLE_EQ(DistillLearningRate(c, 2, 10), 5e-4);
}

TEST(TrainConfig, WritingHasItsOwnRatesUnlessGiven) {
  const TrainConfig small = BudgetPreset("small");
  EXPECT_DOUBLE_EQ(ConfigForTask(small, kPour).lr, 3e-4);
  EXPECT_DOUBLE_EQ(ConfigForTask(small, kWrite).lr, 3e-5);
  EXPECT_EQ(ConfigForTask(small, kWrite).writer_obs, 150);
  EXPECT_EQ(ConfigForTask(BudgetPreset("tiny"), kWrite).writer_obs, 2);
  // Writing's trunk learns real hands from 3000 digits; tiny keeps its 24.
  EXPECT_EQ(ConfigForTask(small, kWrite).pretrain_scenes, 3000);
  EXPECT_EQ(ConfigForTask(BudgetPreset("paper"), kWrite).pretrain_scenes, 3000);
  EXPECT_EQ(ConfigForTask(BudgetPreset("tiny"), kWrite).pretrain_scenes, 24);
  EXPECT_EQ(ConfigForTask(small, kPour).pretrain_scenes, 1000);
  // Writing's later rounds keep its round-0 rate; the tabletop tasks fine-tune.
  const double write_lr[] = {5e-5, 3e-5, 1.5e-5};
  int b = 0;
  for (const char* budget : {"tiny", "small", "paper"}) {
    const TrainConfig p = BudgetPreset(budget);
    EXPECT_DOUBLE_EQ(ConfigForTask(p, kWrite).refine_lr, 1.0) << budget;
    EXPECT_DOUBLE_EQ(ConfigForTask(p, kPour).refine_lr, 0.25) << budget;
    EXPECT_DOUBLE_EQ(ConfigForTask(p, kWrite).lr, write_lr[b]) << budget;
    EXPECT_DOUBLE_EQ(DistillLearningRate(ConfigForTask(p, kWrite), 1, 0), write_lr[b]) << budget;
    ++b;
  }
  // A dataset whose labels are digits trains as writing whatever its name.
  EXPECT_DOUBLE_EQ(ConfigForTask(small, {"board_digits", true}).lr, 3e-5);
  EXPECT_DOUBLE_EQ(ConfigForTask(small, {"board_digits", false}).lr, 3e-4);
  const TrainConfig given =
      ParseTrainConfig(nlohmann::json::parse(R"({"lr":1e-4,"refine_lr":0.5,"writer_obs":7})"), "c");
  EXPECT_DOUBLE_EQ(ConfigForTask(given, kWrite).lr, 1e-4);
  EXPECT_DOUBLE_EQ(ConfigForTask(given, kPour).lr, 1e-4);
  EXPECT_DOUBLE_EQ(ConfigForTask(given, kWrite).refine_lr, 0.5);
  EXPECT_DOUBLE_EQ(ConfigForTask(given, kPour).refine_lr, 0.5);
  EXPECT_EQ(ConfigForTask(given, kWrite).writer_obs, 7);
  EXPECT_DOUBLE_EQ(TrainConfigForTaskJson(small, kWrite).at("refine_lr").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(TrainConfigForTaskJson(small, kPour).at("refine_lr").get<double>(), 0.25);
  // Resolving twice (a resumed run's saved config) changes nothing.
  EXPECT_EQ(TrainConfigToJson(ConfigForTask(ConfigForTask(small, kWrite), kWrite)),
            TrainConfigToJson(ConfigForTask(small, kWrite)));
  EXPECT_EQ(Error(R"({"writer_obs":-1})"),
            "cfg.json: field 'writer_obs': must be in [0, 10000], got -1");
  EXPECT_EQ(Error(R"({"real_digits":1.5})"),
            "cfg.json: field 'real_digits': must be in [0, 1], got 1.5");
  EXPECT_EQ(
      Error(R"({"pretrain_digits":[]})"),
      "cfg.json: field 'pretrain_digits': expected 1..16 entries, \"mnist\" or folders");
  EXPECT_EQ(Error(R"({"pretrain_digits":["mnist", 3]})"),
            "cfg.json: field 'pretrain_digits': expected \"mnist\" or a folder, got 3");
  EXPECT_EQ(ParseTrainConfig(nlohmann::json::parse(R"({"pretrain_digits":["mnist","mine/"]})"), "c")
                .pretrain_digits,
            (std::vector<std::string>{"mnist", "mine/"}));
}

TEST(Table1, MethodsKeepTheBudget) {
  const TrainConfig base = BudgetPreset("small");
  const auto methods = Table1Methods();
  ASSERT_EQ(methods.size(), 8u);
  for (const auto& m : methods) {
    const TrainConfig c = MethodConfig(m, base);
    // Every method sees the same number of observations and epochs in total.
    EXPECT_EQ(c.rounds * c.obs_per_region, base.rounds * base.obs_per_region) << m.name;
    EXPECT_EQ(c.rounds * c.epochs, base.rounds * base.epochs) << m.name;
    EXPECT_EQ(c.convs.size(), base.convs.size());
  }
  EXPECT_EQ(MethodConfig(methods.back(), base).rounds, base.rounds);
  EXPECT_EQ(MethodConfig(methods.back(), base).head, nn::HeadType::kNdp);
}

}  // namespace
}  // namespace hndp::trainer::driver
