#include "hndp/io/utc_clock.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cctype>
#include <ctime>

namespace {

TEST(UtcClock, FormatsSecondsAndMilliseconds) {
  EXPECT_EQ(hndp::io::FormatUtc(0), "1970-01-01T00:00:00Z");
  EXPECT_EQ(hndp::io::FormatUtc(1766395500), "2025-12-22T09:25:00Z");
  EXPECT_EQ(hndp::io::FormatUtc(1766395500, 7), "2025-12-22T09:25:00.007Z");
}

// Restores SOURCE_DATE_EPOCH as the test found it.
class SourceDateEpoch : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = ::getenv("SOURCE_DATE_EPOCH")) saved_ = v, had_ = true;
  }
  void TearDown() override {
    if (had_)
      ::setenv("SOURCE_DATE_EPOCH", saved_.c_str(), 1);
    else
      ::unsetenv("SOURCE_DATE_EPOCH");
  }
  std::string saved_;
  bool had_ = false;
};

TEST_F(SourceDateEpoch, FixesUtcNowButNotTheRecordingClock) {
  ::setenv("SOURCE_DATE_EPOCH", "1766395500", 1);
  EXPECT_EQ(hndp::io::UtcNow(), "2025-12-22T09:25:00Z");
  const std::time_t before = std::time(nullptr);
  const std::string now = hndp::io::UtcNowMilliseconds();
  // "YYYY-MM-DDTHH:MM:SS.mmmZ" (std::regex trips GCC 12's -Wmaybe-uninitialized under ASan).
  ASSERT_EQ(now.size(), 24u) << now;
  EXPECT_EQ(now[19], '.');
  EXPECT_TRUE(std::isdigit(now[20]) && std::isdigit(now[21]) && std::isdigit(now[22])) << now;
  EXPECT_EQ(now[23], 'Z');
  // The wall clock: the same second as time(), or the next.
  const std::string second = now.substr(0, 19) + "Z";
  EXPECT_TRUE(second == hndp::io::FormatUtc(before) || second == hndp::io::FormatUtc(before + 1))
      << now;
}

TEST_F(SourceDateEpoch, UtcNowIsTheWallClockWithoutIt) {
  ::unsetenv("SOURCE_DATE_EPOCH");
  const std::time_t before = std::time(nullptr);
  const std::string now = hndp::io::UtcNow();
  EXPECT_TRUE(now == hndp::io::FormatUtc(before) || now == hndp::io::FormatUtc(before + 1)) << now;
}

}  // namespace
