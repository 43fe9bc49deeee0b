// CANopen master bring-up against 7 simulated drives: the exact frames on
// the bus, SDO aborts and timeouts, boot-up timeout, fault reset, bus-load
// refusal.
#include "hndp/bridge/master.h"

#include <gtest/gtest.h>

#include "hndp/bridge/bus_load.h"
#include "sim_rig.h"
#include "sniffer.h"

namespace hndp::bridge::test {
namespace {

TEST(MasterBringUp, SendsTheCiA402ConfigurationSequenceByteExact) {
  Rig rig;
  Sniffer sniff(rig.bus);
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  std::string missing;
  // Node 1 at 50 Hz: reset communication, boot-up, device type, statusword,
  // CSP, interpolation period 20e-3 s, cycle 20000 us, heartbeat 100 ms,
  // RPDO1 = 0x607A + 0x6040 (disable, clear, map, count, sync, enable), TPDO1
  // = 0x6064 + 0x6041, modes display, position, target = position, NMT start,
  // controlword 0x06 / 0x07 / 0x0F each with a statusword read.
  const std::vector<std::string> exact = {
      "000#8201",
      "701#00",
      "601#4000100000000000",
      "581#4300100092010200",
      "601#4041600000000000",
      "601#2F60600008000000",
      "581#6060600000000000",
      "601#2FC2600114000000",
      "601#2FC26002FD000000",
      "601#23061000204E0000",
      "601#2B17100064000000",
      "601#2300140101020080",  // 0x1400:1 = 0x80000201 (RPDO invalid)
      "601#2F00160000000000",  // 0x1600:0 = 0
      "601#2300160120007A60",  // 0x1600:1 = 0x607A0020
      "601#2300160210004060",  // 0x1600:2 = 0x60400010
      "601#2F00160002000000",  // 0x1600:0 = 2
      "601#2F00140201000000",  // 0x1400:2 = 1 (synchronous)
      "601#2300140101020000",  // 0x1400:1 = 0x201 (valid)
      "601#2300180181010080",  // 0x1800:1 = 0x80000181
      "601#2F001A0000000000",
      "601#23001A0120006460",  // 0x1A00:1 = 0x60640020
      "601#23001A0210004160",  // 0x1A00:2 = 0x60410010
      "601#2F001A0002000000",
      "601#2F00180201000000",
      "601#2300180181010000",
      "601#4061600000000000",
      "581#4F61600008000000",
      "601#4064600000000000",
      "000#0101",
      "000#0107",
      "601#2B40600006000000",
      "601#2B40600007000000",
      "601#2B4060000F000000",
  };
  EXPECT_TRUE(sniff.HasInOrder(exact, &missing)) << "missing " << missing;
  // Position 0x6064 of node 1 at home (q = 0 rad) is 0 counts; node 2 at -pi/4.
  const int32_t c2 = RadToCounts(rig.cfg.joint[1], kPandaHome[1]);
  char up[64];
  std::snprintf(up, sizeof up, "582#43646000%02X%02X%02X%02X", c2 & 0xFF, (c2 >> 8) & 0xFF,
                (c2 >> 16) & 0xFF, (c2 >> 24) & 0xFF);
  EXPECT_TRUE(sniff.HasInOrder({"602#4064600000000000", up}, &missing)) << "missing " << missing;
}

TEST(MasterBringUp, FirstCycleSendsRpdosThenSync) {
  Rig rig;
  ASSERT_TRUE(rig.master->BringUp());
  Sniffer sniff(rig.bus);
  double q[7];
  for (int j = 0; j < 7; ++j) q[j] = kPandaHome[j];
  ASSERT_TRUE(rig.master->Cycle(q));
  ASSERT_GE(sniff.lines.size(), 8u + 7u);
  for (int j = 0; j < 7; ++j) {
    const CanFrame& f = sniff.frames[static_cast<size_t>(j)];
    EXPECT_EQ(f.id, 0x201u + static_cast<uint32_t>(j));
    ASSERT_EQ(f.len, 6);
    EXPECT_EQ(static_cast<int32_t>(GetU32(f.data)), RadToCounts(rig.cfg.joint[j], kPandaHome[j]));
    EXPECT_EQ(GetU16(f.data + 4), 0x000F);
  }
  EXPECT_EQ(sniff.lines[7], "080#");
  // Each drive answers the SYNC with its TPDO: position + statusword 0x1237
  // (Operation enabled, voltage, remote, CSP following).
  for (int j = 0; j < 7; ++j) {
    const CanFrame& f = sniff.frames[static_cast<size_t>(8 + j)];
    EXPECT_EQ(f.id, 0x181u + static_cast<uint32_t>(j));
    EXPECT_EQ(GetU16(f.data + 4), 0x1237);
  }
}

TEST(MasterBringUp, DecodesSdoAbortCodes) {
  Rig rig;
  ASSERT_TRUE(rig.master->BringUp());
  EXPECT_FALSE(
      rig.master->SdoWrite(0, 0x6060, 0, 3, 1));  // profile position: not supported by the sim
  EXPECT_EQ(rig.master->fault().cause, FaultCause::kSdoAbort);
  EXPECT_EQ(rig.master->fault().sdo_abort, 0x06090030u);
  EXPECT_STREQ(rig.master->fault().message,
               "node 1 (j1): SDO write 0x6060:00 = 0x3 aborted: 0x06090030 invalid value for "
               "parameter (download only)");
  auto rig2 = std::make_unique<Rig>();
  ASSERT_TRUE(rig2->master->BringUp());
  uint32_t v = 0;
  EXPECT_FALSE(rig2->master->SdoRead(4, 0x2000, 0, &v));
  EXPECT_STREQ(rig2->master->fault().message,
               "node 5 (j5): SDO read 0x2000:00 aborted: 0x06020000 object does not exist in the "
               "object dictionary");
  auto rig3 = std::make_unique<Rig>();
  ASSERT_TRUE(rig3->master->BringUp());
  EXPECT_FALSE(rig3->master->SdoWrite(0, 0x6041, 0, 0, 2));
  EXPECT_EQ(rig3->master->fault().sdo_abort, 0x06010002u);
}

TEST(MasterBringUp, SdoTimeoutNamesTheObjectAndALateReplyIsNotTakenForTheNext) {
  Rig rig;
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  // Node 2's SDO replies reach the master 150 ms late (timeout 100 ms).
  LinkFaults late;
  late.id_mask = 0x7FF;
  late.id_match = 0x582;
  late.delay_ns = 150 * kNsPerMs;
  rig.bus.SetFaults(rig.port, late);
  const int64_t t0 = rig.clock.Now();
  uint32_t v = 0;
  EXPECT_FALSE(rig.master->SdoRead(1, 0x6041, 0, &v));
  EXPECT_EQ(rig.master->fault().cause, FaultCause::kSdoTimeout);
  EXPECT_EQ(rig.master->fault().node, 2);
  EXPECT_STREQ(rig.master->fault().message,
               "node 2 (j2): no SDO reply within 100 ms reading 0x6041:00");
  EXPECT_GE(rig.clock.Now() - t0, 100 * kNsPerMs);
  EXPECT_LT(rig.clock.Now() - t0, 110 * kNsPerMs);
  // The statusword reply arrives while nobody waits; the next read (position
  // actual) must skip it and return its own object's value.
  rig.clock.SleepUntil(rig.clock.Now() + 100 * kNsPerMs);
  rig.bus.ClearFaults(rig.port);
  ASSERT_TRUE(rig.master->SdoRead(1, 0x6064, 0, &v));
  ASSERT_NE(rig.drives->drive(1).position(), 0);  // j2 rests at -pi/4
  EXPECT_EQ(static_cast<int32_t>(v), rig.drives->drive(1).position());
}

TEST(MasterBringUp, NamedErrorWhenANodeNeverBootsUp) {
  Rig rig;
  rig.drives->drive(2).InjectDropFrames(true);  // node 3 unpowered / wrong id
  const int64_t t0 = rig.clock.Now();
  EXPECT_FALSE(rig.master->BringUp());
  EXPECT_EQ(rig.master->fault().cause, FaultCause::kBootTimeout);
  EXPECT_EQ(rig.master->fault().node, 3);
  EXPECT_STREQ(rig.master->fault().message,
               "node 3 (j3): no boot-up message (0x703#00) within 2000 ms after NMT reset "
               "communication; is the drive powered and set to node id 3?");
  EXPECT_GE(rig.clock.Now() - t0, 2000 * kNsPerMs);
  EXPECT_LT(rig.clock.Now() - t0, 2100 * kNsPerMs);
}

TEST(MasterBringUp, ResetsADriveThatStartsInFault) {
  Rig rig(50.0, PandaConfig(), kPandaHome, /*start_in_fault=*/true);
  Sniffer sniff(rig.bus);
  for (int j = 0; j < 7; ++j) ASSERT_EQ(rig.drives->drive(j).state(), cia402::State::kFault);
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  std::string missing;
  EXPECT_TRUE(sniff.HasInOrder({"601#4041600000000000", "581#4B41600008020000",  // Fault
                                "601#403F600000000000", "581#4B3F600000500000",  // 0x5000
                                "601#2B40600000000000", "601#2B40600080000000",  // bit 7 edge
                                "081#0000000000000000",                          // EMCY error reset
                                "601#2F60600008000000"},
                               &missing))
      << "missing " << missing;
  for (int j = 0; j < 7; ++j)
    EXPECT_EQ(rig.drives->drive(j).state(), cia402::State::kOperationEnabled);
}

TEST(MasterBringUp, RefusesConfigurationsOverTheBusLoadLimitAndPrintsTheFigure) {
  Rig rig(1000.0);
  Sniffer sniff(rig.bus);
  EXPECT_FALSE(rig.master->BringUp());
  EXPECT_EQ(rig.master->fault().cause, FaultCause::kBusLoad);
  // 7 x 115 (RPDO) + 55 (SYNC) + 7 x 115 (TPDO) = 1665 bit/cycle at 1 kHz,
  // + 70 heartbeats/s x 65 bit: 1 669 550 bit/s on 1 Mbit/s.
  EXPECT_STREQ(rig.master->fault().message,
               "estimated bus load 167.0% (worst-case stuffing: 7 nodes, 1000 Hz, 1665 bit/cycle, "
               "1000 kbit/s) exceeds the allowed 70%; lower --rate or raise max_bus_load");
  EXPECT_TRUE(sniff.lines.empty() || sniff.lines[0] == "701#00");  // nothing sent by the master
  for (const auto& l : sniff.lines) EXPECT_NE(l.substr(0, 4), "000#");
}

TEST(BusLoad, WorstCaseBitStuffingMatchesTheLiterature) {
  // Davis et al. 2007: 8-byte standard frame 135 bits, extended 160 bits; empty frame 55.
  EXPECT_EQ(WorstCaseFrameBits(8), 135);
  EXPECT_EQ(WorstCaseFrameBits(8, true), 160);
  EXPECT_EQ(WorstCaseFrameBits(0), 55);
  EXPECT_EQ(WorstCaseFrameBits(6), 115);
  BusConfig c = PandaConfig();
  const BusLoad l = EstimateBusLoad(c, 50.0);
  EXPECT_DOUBLE_EQ(l.bits_per_cycle, 1665.0);
  EXPECT_NEAR(l.load, (1665.0 * 50 + 70 * 65) / 1e6, 1e-12);
  // Largest rate under 70% with 7 Panda nodes on 1 Mbit/s: about 417 Hz.
  EXPECT_LT(EstimateBusLoad(c, 417.0).load, 0.70);
  EXPECT_GT(EstimateBusLoad(c, 418.0).load, 0.70);
}

}  // namespace
}  // namespace hndp::bridge::test
