#include "hndp/splitmix64.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hndp/constants.h"

namespace {

// The reference outputs for seed 0 (Vigna's splitmix64.c): the stream must
// not change, since seeds name datasets, scenes and model weights.
TEST(SplitMix64, MatchesTheReferenceStream) {
  std::uint64_t state = 0;
  EXPECT_EQ(hndp::SplitMix64(state), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(hndp::SplitMix64(state), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(hndp::SplitMix64(state), 0x06C45D188009454Full);
  EXPECT_EQ(state, 3 * 0x9E3779B97F4A7C15ull);
}

TEST(Constants, PiIsTheClosestDouble) { EXPECT_EQ(hndp::kPi, std::acos(-1.0)); }

}  // namespace
