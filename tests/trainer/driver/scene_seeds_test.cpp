// The evaluation protocol's scene seeds: the named sets, the lists users type
// (with their ceiling and one-line errors), and that validation and test
// never share a seed or a scene.
#include "hndp/trainer/driver/scene_seeds.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "hndp/trainer/task.h"

namespace {

using namespace hndp::trainer;
using namespace hndp::trainer::driver;

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseSceneSeeds(text);
  } catch (const SceneSeedError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneSeeds, NamedSetsAreTheDocumentedRanges) {
  const std::vector<uint64_t> test = ParseSceneSeeds("test");
  ASSERT_EQ(test.size(), 100u);
  EXPECT_EQ(test.front(), 100000u);
  EXPECT_EQ(test.back(), 100099u);
  const std::vector<uint64_t> validation = ParseSceneSeeds("validation");
  ASSERT_EQ(validation.size(), 100u);
  EXPECT_EQ(validation.front(), 0u);
  EXPECT_EQ(validation.back(), 99u);
  EXPECT_EQ(SceneSeedsText(test), "100000-100099");
  // Ten scenes at each of ten held-out locations (seed % 10).
  for (int location = 0; location < 10; ++location) {
    int n = 0;
    for (uint64_t s : test) n += s % 10 == uint64_t(location) ? 1 : 0;
    EXPECT_EQ(n, 10) << location;
  }
}

TEST(SceneSeeds, ValidationAndTestNeverOverlap) {
  EXPECT_LT(kValidationReserve.last, kTestReserve.first);
  EXPECT_TRUE(kValidationReserve.Contains(kValidationSeeds.first));
  EXPECT_TRUE(kValidationReserve.Contains(kValidationSeeds.last));
  EXPECT_TRUE(kTestReserve.Contains(kTestSeeds.first));
  EXPECT_TRUE(kTestReserve.Contains(kTestSeeds.last));
  EXPECT_EQ(CountValidationSeeds(ParseSceneSeeds("test")), 0u);
  EXPECT_EQ(CountValidationSeeds(ParseSceneSeeds("validation")), 100u);
  EXPECT_EQ(CountValidationSeeds(ParseSceneSeeds("99998-100001")), 2u);
  // Distinct seeds draw distinct scenes: no test scene repeats a validation one.
  for (const char* name : {"pour", "scoop"}) {
    const auto task = MakeTask(name);
    std::set<std::vector<double>> seen;
    for (const char* set : {"validation", "test"})
      for (const uint64_t s : ParseSceneSeeds(set)) {
        const Scene sc = task->SampleScene(Split::kTest, int(s % 10), 0, s);
        const Perturbation& p = sc.perturbation;
        EXPECT_TRUE(seen.insert({double(sc.region), p.camera_shift[0], p.light_gain,
                                 p.object_shift[0], p.object_shift[1]})
                        .second)
            << name << " seed " << s;
      }
  }
}

TEST(SceneSeeds, ListsAndRanges) {
  EXPECT_EQ(ParseSceneSeeds("7"), std::vector<uint64_t>{7});
  EXPECT_EQ(ParseSceneSeeds("3,5,7-9"), (std::vector<uint64_t>{3, 5, 7, 8, 9}));
  EXPECT_EQ(SceneSeedsText({3, 5, 7, 8, 9}), "3, 5, 7-9");
  EXPECT_EQ(ParseSceneSeeds("9999999999999999999").front(), 9999999999999999999ull);
  EXPECT_EQ(ParseSceneSeeds("100000-109999").size(), kMaxSceneSeeds);
}

TEST(SceneSeeds, BadListsAreNamedBeforeAnyWork) {
  EXPECT_EQ(ErrorOf(""), "empty (give test, validation or seeds like 3,7-9)");
  EXPECT_EQ(ErrorOf("9-3"), "range '9-3' runs backwards");
  EXPECT_EQ(ErrorOf("1,,2"), "item '' is not a seed (0 to 9999999999999999999) or a range A-B");
  EXPECT_EQ(ErrorOf("-5"), "item '-5' is not a seed (0 to 9999999999999999999) or a range A-B");
  EXPECT_EQ(ErrorOf("1-2-3"),
            "item '1-2-3' is not a seed (0 to 9999999999999999999) or a range A-B");
  EXPECT_EQ(ErrorOf("Test"), "item 'Test' is not a seed (0 to 9999999999999999999) or a range A-B");
  EXPECT_EQ(ErrorOf("99999999999999999999"),
            "item '99999999999999999999' is not a seed (0 to 9999999999999999999) or a range A-B");
  EXPECT_EQ(ErrorOf(" 5"), "item ' 5' is not a seed (0 to 9999999999999999999) or a range A-B");
  // The ceiling holds for a range too big to list (checked from its ends).
  EXPECT_EQ(ErrorOf("0-9999999999999999999"),
            "more than 10000 scenes (item '0-9999999999999999999')");
  EXPECT_EQ(ErrorOf("0-9999,20000"), "more than 10000 scenes (item '20000')");
  EXPECT_EQ(ErrorOf("5,3-6"), "seed 5 is listed twice");
}

}  // namespace
