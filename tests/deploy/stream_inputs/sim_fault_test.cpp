#include "hndp/deploy/sim_fault.h"

#include <gtest/gtest.h>

#include <string>

#include "hndp/io/error.h"

namespace {

using hndp::deploy::ParseSimFaults;

hndp::bridge::BusConfig PandaBus() {
  hndp::bridge::BusConfig cfg;
  std::string error;
  EXPECT_TRUE(hndp::bridge::LoadBusConfig(HNDP_BRIDGE_DEFAULT_CONFIG, &cfg, &error)) << error;
  return cfg;
}

std::string ErrorOf(const std::string& spec) {
  try {
    ParseSimFaults({spec}, PandaBus());
  } catch (const hndp::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SimFault, NodesBecomeJointsOfTheBusConfig) {
  const auto faults = ParseSimFaults({"emcy:3:0.5", "busoff:1.25", "drop:7:0"}, PandaBus());
  ASSERT_EQ(faults.size(), 3u);
  EXPECT_EQ(faults[0].kind, "emcy");
  EXPECT_EQ(faults[0].joint, 2);  // node 3 is the third joint of the Panda bus
  EXPECT_DOUBLE_EQ(faults[0].at, 0.5);
  EXPECT_EQ(faults[1].kind, "busoff");
  EXPECT_EQ(faults[1].joint, -1);
  EXPECT_DOUBLE_EQ(faults[1].at, 1.25);
  EXPECT_EQ(faults[2].joint, 6);
  EXPECT_FALSE(faults[2].done);
}

TEST(SimFault, BadSpecsAreNamed) {
  EXPECT_EQ(
      ErrorOf("spark:1:0"),
      "--sim-fault 'spark:1:0': unknown kind 'spark' (emcy, heartbeat, freeze, drop, busoff)");
  EXPECT_EQ(ErrorOf("emcy:9:0"), "--sim-fault 'emcy:9:0': node '9' is not in the bus config");
  EXPECT_EQ(ErrorOf("emcy:1x:0"), "--sim-fault 'emcy:1x:0': node '1x' is not in the bus config");
  EXPECT_EQ(ErrorOf("freeze:2"), "--sim-fault 'freeze:2': expected freeze:NODE:T");
  EXPECT_EQ(ErrorOf("busoff:-1"),
            "--sim-fault 'busoff:-1': time '-1' is not a number of seconds >= 0");
  EXPECT_EQ(ErrorOf(""), "--sim-fault '': expected KIND:NODE:T or busoff:T");
}

}  // namespace
