#include "hndp/bridge/bus_config.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hndp::bridge {
namespace {

const char* kGood = R"({"bitrate": 500000, "heartbeat_ms": 50, "heartbeat_timeout_ms": 120,
  "joints": [ {"name": "shoulder", "node_id": 10, "counts_per_rad": 1000, "offset_counts": 500, "direction": -1},
              {"node_id": 11, "counts_per_rad": 2000.5} ]})";

TEST(BusConfig, ParsesFieldsAndDefaults) {
  BusConfig c;
  std::string err;
  ASSERT_TRUE(ParseBusConfig(kGood, "bus.json", &c, &err)) << err;
  EXPECT_EQ(c.bitrate, 500000u);
  EXPECT_EQ(c.heartbeat_ms, 50);
  EXPECT_EQ(c.joints, 2);
  EXPECT_STREQ(c.joint[0].name, "shoulder");
  EXPECT_STREQ(c.joint[1].name, "j2");
  EXPECT_EQ(c.joint[0].node_id, 10);
  EXPECT_EQ(c.joint[1].direction, 1);
  EXPECT_DOUBLE_EQ(c.max_bus_load, 0.70);
  // counts = 500 - round(1000 q)
  EXPECT_EQ(RadToCounts(c.joint[0], 0.25), 250);
  EXPECT_DOUBLE_EQ(CountsToRad(c.joint[0], 250), 0.25);
  EXPECT_EQ(RadToCounts(c.joint[1], -1.0), -2000);  // nearest count
}

TEST(BusConfig, ShippedPandaConfigHasNodes1To7) {
  BusConfig c;
  std::string err;
  ASSERT_TRUE(LoadBusConfig(HNDP_BRIDGE_DEFAULT_CONFIG, &c, &err)) << err;
  ASSERT_EQ(c.joints, 7);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(c.joint[j].node_id, j + 1);
  EXPECT_NEAR(c.joint[0].counts_per_rad, 524288.0 / (2 * M_PI), 1e-3);  // 19-bit per revolution
}

void ExpectError(const std::string& json, const std::string& message) {
  BusConfig c;
  std::string err;
  EXPECT_FALSE(ParseBusConfig(json, "bus.json", &c, &err));
  EXPECT_EQ(err, message);
}

TEST(BusConfig, ErrorsNameTheFileAndField) {
  ExpectError("{",
              "bus.json: not valid JSON (parse error at line 1, "
              "column 2: syntax error while parsing object key - unexpected end of input; "
              "expected string literal)");
  ExpectError(R"({"joints": []})", "bus.json: joints: need 1..16 entries, got 0");
  ExpectError(R"({"joints": [{"node_id": 0, "counts_per_rad": 1}]})",
              "bus.json: joints[0].node_id: 0 is not in 1..127");
  ExpectError(R"({"joints": [{"node_id": 3}]})", "bus.json: joints[0].counts_per_rad: missing");
  ExpectError(
      R"({"joints": [{"node_id": 3, "counts_per_rad": 1}, {"node_id": 3, "counts_per_rad": 1}]})",
      "bus.json: joints[1].node_id: 3 is already used by joints[0]");
  ExpectError(R"({"joints": [{"node_id": 3, "counts_per_rad": 1, "direction": 0}]})",
              "bus.json: joints[0].direction: must be 1 or -1");
  ExpectError(
      R"({"heartbeat_ms": 100, "heartbeat_timeout_ms": 100, "joints": [{"node_id": 1, "counts_per_rad": 1}]})",
      "bus.json: heartbeat_timeout_ms: must be larger than heartbeat_ms (100)");
  ExpectError(R"({"bitrate": "fast", "joints": []})", "bus.json: bitrate: must be a number");
}

// Found by tests/fuzz/bus_config: a number past double's range is nlohmann's
// out_of_range (406), not a parse_error, and escaped as std::terminate.
TEST(BusConfig, NumberPastDoubleRangeIsAnError) {
  ExpectError(R"({"bitrate": 1e400, "joints": []})",
              "bus.json: number overflow parsing '1e400'");
}

}  // namespace
}  // namespace hndp::bridge
