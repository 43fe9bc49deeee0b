#include "hndp/io/comma_list.h"

#include <gtest/gtest.h>

#include "hndp/io/error.h"

namespace {

using hndp::io::ParseNumberList;
using hndp::io::SplitCommaList;
using Strings = std::vector<std::string>;

TEST(CommaList, SplitsKeepingEmptyItems) {
  EXPECT_EQ(SplitCommaList("scoop,pour"), (Strings{"scoop", "pour"}));
  EXPECT_EQ(SplitCommaList("a,,b,"), (Strings{"a", "", "b", ""}));
  EXPECT_EQ(SplitCommaList(""), (Strings{""}));
  EXPECT_EQ(SplitCommaList(" a "), (Strings{" a "}));
}

TEST(CommaList, ParsesNumbers) {
  EXPECT_EQ(ParseNumberList("0,-0.7854,1e-3", "--q"), (std::vector<double>{0, -0.7854, 1e-3}));
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseNumberList(text, "--sim-start");
  } catch (const hndp::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CommaList, NamesTheBadItem) {
  EXPECT_EQ(ErrorOf("0,x,1"), "--sim-start: item 2 ('x') is not a finite number");
  EXPECT_EQ(ErrorOf("0,,1"), "--sim-start: item 2 ('') is not a finite number");
  EXPECT_EQ(ErrorOf("1.5rad"), "--sim-start: item 1 ('1.5rad') is not a finite number");
  EXPECT_EQ(ErrorOf("0,inf"), "--sim-start: item 2 ('inf') is not a finite number");
  EXPECT_EQ(ErrorOf("1e999"), "--sim-start: item 1 ('1e999') is not a finite number");
  EXPECT_EQ(ErrorOf(""), "--sim-start: item 1 ('') is not a finite number");
}

}  // namespace
