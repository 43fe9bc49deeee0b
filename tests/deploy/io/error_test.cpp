#include "hndp/io/error.h"

#include <gtest/gtest.h>

namespace {

TEST(InputError, NamesFileLineAndField) {
  const hndp::InputError e("data/demo.csv", 3, "column 2 'q1'", "'x' is not a number");
  EXPECT_STREQ(e.what(), "data/demo.csv:3: column 2 'q1': 'x' is not a number");
  EXPECT_EQ(e.file(), "data/demo.csv");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "column 2 'q1'");
}

TEST(InputError, LeavesOutWhatIsNotKnown) {
  EXPECT_STREQ(hndp::InputError("cfg.json", 0, "budget", "unknown").what(),
               "cfg.json: budget: unknown");
  EXPECT_STREQ(hndp::InputError("", 0, "--seed", "not a number").what(), "--seed: not a number");
  EXPECT_STREQ(hndp::InputError("x.png", 0, "", "truncated").what(), "x.png: truncated");
  EXPECT_STREQ(hndp::InputError("as given").what(), "as given");
}

TEST(InputError, IsAnErrorAndARuntimeError) {
  try {
    throw hndp::InputError("f", 1, "", "bad");
  } catch (const hndp::Error& e) {
    EXPECT_STREQ(e.what(), "f:1: bad");
  }
  EXPECT_THROW(throw hndp::Error("x"), std::runtime_error);
}

}  // namespace
