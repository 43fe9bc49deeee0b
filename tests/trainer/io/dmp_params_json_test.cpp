// DMP parameter JSON: golden files read as parameters, round trip, field errors.
#include <gtest/gtest.h>

#include <string>

#include "hndp/trainer/dmp_params_json.h"

namespace hndp::trainer {
namespace {

const std::string kBase =
    R"("dof": 2, "n_basis": 3, "a_x": 1, "a_z": 25, "tau": 1, "w": [[1,2,3],[4,5,6]],
       "goal": [0.5, -0.5], "y0": [0, 0.1], "dy0": [0, 0])";

std::string ErrorOf(const std::string& fields) {
  try {
    ParseDmpParamsJson("{" + fields + "}", "P.json");
  } catch (const FileFormatError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DmpParamsJson, GoldenFileIsAParameterFile) {
  const DmpParams p =
      ReadDmpParamsJson(std::string(HNDP_TEST_DATA_DIR) + "/dmp_golden/dof7_n10_t350_panda.json");
  EXPECT_EQ(p.settings.dof, 7);
  EXPECT_EQ(p.settings.n_basis, 10);
  EXPECT_EQ(p.settings.points, 350);  // T = substeps, l = 1 by default
  EXPECT_EQ(p.settings.substeps_per_point, 1);
  EXPECT_EQ(p.settings.forcing, ForcingMode::kScaled);
  EXPECT_EQ(p.w.size(), 70u);
}

TEST(DmpParamsJson, PointsAndSubstepsPerPoint) {
  auto parse = [](const std::string& extra) {
    return ParseDmpParamsJson("{" + kBase + ", \"substeps\": 300" + extra + "}", "P.json").settings;
  };
  EXPECT_EQ(parse("").points, 300);
  EXPECT_EQ(parse(", \"points\": 100").substeps_per_point, 3);
  EXPECT_EQ(parse(", \"substeps_per_point\": 2").points, 150);
  const DmpSettings s =
      parse(", \"points\": 150, \"substeps_per_point\": 2, \"forcing\": \"unscaled\"");
  EXPECT_EQ(s.points, 150);
  EXPECT_EQ(s.forcing, ForcingMode::kUnscaled);
}

TEST(DmpParamsJson, RoundTripIsExact) {
  DmpParams p = ParseDmpParamsJson("{" + kBase + ", \"substeps\": 40, \"points\": 20}", "P.json");
  p.w[4] = 0.1 + 0.2;  // not representable in short decimal
  p.settings.forcing = ForcingMode::kUnscaled;
  const DmpParams q = ParseDmpParamsJson(DmpParamsToJson(p), "Q.json");
  EXPECT_EQ(q.w, p.w);
  EXPECT_EQ(q.goal, p.goal);
  EXPECT_EQ(q.y0, p.y0);
  EXPECT_EQ(q.settings.points, 20);
  EXPECT_EQ(q.settings.substeps_per_point, 2);
  EXPECT_EQ(q.settings.forcing, ForcingMode::kUnscaled);
}

TEST(DmpParamsJson, ErrorsNameFileAndField) {
  const std::string ok = kBase + ", \"substeps\": 300";
  EXPECT_EQ(ErrorOf(ok), "(no error)");
  EXPECT_EQ(ErrorOf(kBase), "P.json: missing field 'substeps'");
  EXPECT_EQ(ErrorOf(ok + ", \"points\": 7"),
            "P.json: field 'points' (7) must divide substeps (300): substeps = points * "
            "substeps_per_point");
  EXPECT_EQ(ErrorOf(ok + ", \"points\": 100, \"substeps_per_point\": 2"),
            "P.json: field 'substeps' (300) must equal points (100) * substeps_per_point (2)");
  EXPECT_EQ(ErrorOf(ok + ", \"forcing\": \"half\""),
            "P.json: field 'forcing' must be \"scaled\" or \"unscaled\", found \"half\"");
  std::string bad = ok;
  bad.replace(bad.find("[[1,2,3],[4,5,6]]"), 17, "[[1,2,3],[4,5]]");
  EXPECT_EQ(ErrorOf(bad), "P.json: field 'w' row 1 must have 3 numbers (n_basis), found 2");
  bad = ok;
  bad.replace(bad.find("[0.5, -0.5]"), 11, "[0.5]");
  EXPECT_EQ(ErrorOf(bad),
            "P.json: field 'goal' must be an array of 2 numbers (dof), found 1 entries");
  bad = ok;
  bad.replace(bad.find("\"n_basis\": 3"), 12, "\"n_basis\": 1");
  EXPECT_EQ(ErrorOf(bad), "P.json: field 'n_basis' must be an integer >= 2, found 1");
  bad = ok;
  bad.replace(bad.find("\"tau\": 1"), 8, "\"tau\": -1");
  EXPECT_EQ(ErrorOf(bad), "P.json: field 'tau' must be > 0, found -1");
  bad = ok;
  bad.replace(bad.find("[0, 0.1]"), 8, "[0, \"a\"]");
  EXPECT_EQ(ErrorOf(bad), "P.json: field 'y0[1]' must be a number, found string");
  try {
    ParseDmpParamsJson("{\"dof\": 2,", "P.json");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("P.json:1:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(": invalid JSON"), std::string::npos) << e.what();
  }
  // 10^5 nested arrays: dump() in the message recursed once per level and
  // overflowed the stack; now refused while parsing.
  try {
    ParseDmpParamsJson("{\"tau\": " + std::string(100000, '[') + std::string(100000, ']') + "}",
                       "P.json");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_EQ(std::string(e.what()), "P.json: arrays and objects nested more than 64 deep");
  }
}

}  // namespace
}  // namespace hndp::trainer
