#include "hndp/io/quoted.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using hndp::io::Quoted;

TEST(Quoted, ShortPrintableTextIsQuotedAsIs) {
  EXPECT_EQ(Quoted("abc"), "'abc'");
  EXPECT_EQ(Quoted(""), "''");
  EXPECT_EQ(Quoted("gel\xC3\xA4nk"), "'gel\xC3\xA4nk'");  // UTF-8 kept
}

TEST(Quoted, ControlBytesAreEscaped) {
  // A UTF-16 header "t" is FF FE 74 00: the NUL ended the printed line.
  EXPECT_EQ(Quoted(std::string("t\0\x1b[2J", 6)), "'t\\x00\\x1b[2J'");
}

TEST(Quoted, LongTextIsCutWithItsSize) {
  EXPECT_EQ(Quoted(std::string(10000000, '1'), 5), "'11111...' (10000000 bytes)");
  EXPECT_EQ(Quoted(std::string(40, 'x')), "'" + std::string(40, 'x') + "'");
}

}  // namespace
