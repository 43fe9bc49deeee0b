#include "hndp/io/decimal.h"

#include <gtest/gtest.h>

namespace {

using hndp::io::ParseDecimal;

TEST(ParseDecimal, ReadsWhatPeopleAndPrintfWrite) {
  double v = 0;
  EXPECT_TRUE(ParseDecimal("-0.785", &v));
  EXPECT_EQ(v, -0.785);
  EXPECT_TRUE(ParseDecimal("+5", &v));
  EXPECT_EQ(v, 5);
  EXPECT_TRUE(ParseDecimal(" 1e-3\r", &v));
  EXPECT_EQ(v, 1e-3);
  EXPECT_TRUE(ParseDecimal("-0", &v));
  EXPECT_EQ(v, 0);
}

TEST(ParseDecimal, RefusesHexInfNanAndOutOfRange) {
  double v = 7;
  for (const char* bad : {"", " ", "0x10", "0X1p3", "inf", "-infinity", "nan", "1e400", "1e-400",
                          "5 5", "5,", "1e", "--1", "18446744073709551616x"}) {
    EXPECT_FALSE(ParseDecimal(bad, &v)) << bad;
  }
  EXPECT_EQ(v, 7);  // untouched
}

}  // namespace
