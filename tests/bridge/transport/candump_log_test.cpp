// candump log format: writer/reader round trip, and interoperability with
// the real tools — can-utils log2asc and Wireshark's CANopen dissector
// (tshark -d can.subdissector,canopen). Both are installed by tools/bootstrap:
// a missing tool fails the test.
#include "hndp/bridge/candump_log.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "hndp/bridge/canopen.h"
#include "sim_rig.h"

namespace hndp::bridge::test {
namespace {

std::string TmpPath(const std::string& name) { return std::string(HNDP_TEST_TMP) + "/" + name; }

std::string RunTool(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) {
    *status = -1;
    return out;
  }
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  *status = pclose(p);
  return out;
}

TEST(CandumpLog, FormatsTheCandumpNotation) {
  char buf[256];
  const uint8_t d[8] = {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0};
  FormatCandumpLine(CanFrame::Classic(0x601, d, 8), 1700000000123456000, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(1700000000.123456) can0 601#2F60600008000000");
  FormatCandumpLine(canopen::SyncFrame(), 5000, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000005) can0 080#");
  CanFrame fd;
  fd.id = 0x123;
  fd.flags = CanFrame::kFd | CanFrame::kFdBrs;
  fd.len = 4;
  fd.data[0] = 0xDE, fd.data[1] = 0xAD, fd.data[2] = 0xBE, fd.data[3] = 0xEF;
  FormatCandumpLine(fd, 0, "can1", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000000) can1 123##1DEADBEEF");
  CanFrame ext = CanFrame::Classic(0x18FEF100, d, 2);
  ext.flags = CanFrame::kExtended;
  FormatCandumpLine(ext, 0, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000000) can0 18FEF100#2F60");
  CanFrame err;
  err.flags = CanFrame::kError;
  err.id = 0x40;  // CAN_ERR_BUSOFF
  err.len = 8;
  FormatCandumpLine(err, 0, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000000) can0 20000040#0000000000000000");
}

TEST(CandumpLog, ReaderRoundTripsAndNamesBadLines) {
  const std::vector<std::string> lines = {"(1700000000.000001) can0 000#8201",
                                          "(1700000000.000002) can0 080#",
                                          "(1700000000.000003) can0 123##1DEADBEEF",
                                          "(1700000000.000004) can0 18FEF100#2F60",
                                          "(1700000000.000005) can0 701#R",
                                          "(1700000000.000006) can0 20000040#0000000000000000"};
  for (const auto& l : lines) {
    CanFrame f;
    int64_t t;
    std::string iface, err;
    ASSERT_TRUE(ParseCandumpLine(l, &f, &t, &iface, &err)) << l << ": " << err;
    char buf[256];
    FormatCandumpLine(f, t, iface.c_str(), buf, sizeof buf);
    EXPECT_EQ(buf, l);
  }
  CanFrame f;
  int64_t t;
  std::string iface, err;
  EXPECT_FALSE(ParseCandumpLine("(1.5) can0 123#00", &f, &t, &iface, &err));
  EXPECT_EQ(err, "timestamp '1.5' is not sec.usec (6 digits)");
  EXPECT_FALSE(ParseCandumpLine("(1.000000) can0 123#0", &f, &t, &iface, &err));
  EXPECT_EQ(err, "odd number of hex digits in payload '0'");
  EXPECT_FALSE(ParseCandumpLine("(1.000000) can0 123#000000000000000000", &f, &t, &iface, &err));
  EXPECT_EQ(err, "payload of 9 bytes exceeds 8");
  EXPECT_FALSE(ParseCandumpLine("(1.000000) can0 800#00", &f, &t, &iface, &err));
  EXPECT_EQ(err, "standard id above 0x7FF");

  const std::string path = TmpPath("bad.log");
  std::ofstream(path) << lines[0] << "\n(x) can0 1#\n";
  std::vector<CandumpRecord> recs;
  EXPECT_FALSE(ReadCandumpLog(path, &recs, &err));
  EXPECT_EQ(err, path + ":2: timestamp 'x' is not sec.usec (6 digits)");
}

// Records a bring-up, a few cycles, a heartbeat and an EMCY through the
// logging endpoint into `name`; the log is then read by can-utils and
// Wireshark. One file per test: ctest runs them in parallel processes.
std::string WriteSessionLog(const std::string& name, std::vector<std::string>* frames) {
  const std::string path = TmpPath(name);
  auto rig = std::make_unique<Rig>();
  CandumpWriter log;
  std::string err;
  EXPECT_TRUE(log.Open(path, "can0", &err)) << err;
  LoggingEndpoint logged(*rig->port, log, rig->clock);
  CanopenMaster master(logged, rig->clock, rig->cfg, rig->limits.data(), 50.0);
  EXPECT_TRUE(master.BringUp()) << master.fault().message;
  double q[7];
  for (int j = 0; j < 7; ++j) q[j] = kPandaHome[j];
  for (int c = 0; c < 8; ++c) {
    rig->clock.SleepUntil(rig->clock.Now() + 20 * kNsPerMs);
    EXPECT_TRUE(master.Cycle(q)) << master.fault().message;
  }
  rig->drives->drive(1).InjectEmcy(canopen::kEmcyFollowingError, rig->clock.Now());
  rig->clock.SleepUntil(rig->clock.Now() + 20 * kNsPerMs);
  EXPECT_FALSE(master.Cycle(q));
  EXPECT_TRUE(log.Close(&err)) << err;
  std::vector<CandumpRecord> recs;
  EXPECT_TRUE(ReadCandumpLog(path, &recs, &err)) << err;
  for (const auto& r : recs) {
    char buf[256];
    FormatCandumpLine(r.frame, 0, "x", buf, sizeof buf);
    frames->push_back(std::string(buf).substr(13));
  }
  return path;
}

TEST(CandumpLog, LogsOpenInCanUtilsLog2asc) {
  std::vector<std::string> frames;
  const std::string path = WriteSessionLog("session_log2asc.log", &frames);
  ASSERT_GT(frames.size(), 300u);
  const std::string asc = TmpPath("session.asc");
  int status = 0;
  const std::string out = RunTool("log2asc -I " + path + " -O " + asc + " can0", &status);
  ASSERT_EQ(status, 0) << "log2asc (can-utils, installed by tools/bootstrap) failed: " << out;
  std::ifstream in(asc);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // Vector ASC lines: "<time> 1  601             Rx   d 8 2F 60 60 00 08 00 00 00"
  EXPECT_NE(text.find("601             Rx   d 8 2F 60 60 00 08 00 00 00"), std::string::npos)
      << text.substr(0, 2000);
  EXPECT_NE(text.find("80              Rx   d 0"), std::string::npos);        // SYNC
  EXPECT_NE(text.find("82              Rx   d 8 11 86"), std::string::npos);  // EMCY of node 2
  int data_lines = 0;
  std::istringstream ls(text);
  std::string l;
  while (std::getline(ls, l)) data_lines += l.find(" Rx   d ") != std::string::npos;
  EXPECT_EQ(data_lines, static_cast<int>(frames.size()));
}

TEST(CandumpLog, WiresharkDecodesNmtSyncPdoSdoHeartbeatAndEmcy) {
  std::vector<std::string> frames;
  const std::string path = WriteSessionLog("session_tshark.log", &frames);
  int status = 0;
  // One line per frame: CANopen function as Wireshark names it.
  const std::string out = RunTool("tshark -r " + path +
                                      " -d can.subdissector,canopen -T fields -e frame.number "
                                      "-e _ws.col.Info",
                                  &status);
  ASSERT_EQ(status, 0) << "tshark (installed by tools/bootstrap) failed: " << out;
  std::map<std::string, int> seen;
  int lines = 0;
  std::istringstream ls(out);
  std::string l;
  while (std::getline(ls, l)) {
    if (l.empty() || l.find("Running as user") != std::string::npos) continue;
    ++lines;
    for (const char* k :
         {"NMT: Reset communication", "NMT: Start remote node", "SYNC", "PDO1 (rx)", "PDO1 (tx)",
          "Default-SDO (rx)", "Default-SDO (tx)", "NMT Error Control: Boot-up",
          "NMT Error Control: Operational", "EMCY", "Malformed"})
      if (l.find(k) != std::string::npos) ++seen[k];
  }
  EXPECT_EQ(lines, static_cast<int>(frames.size())) << out.substr(0, 3000);
  EXPECT_EQ(seen["NMT: Reset communication"], 7);
  EXPECT_EQ(seen["NMT: Start remote node"], 7);
  EXPECT_EQ(seen["NMT Error Control: Boot-up"], 14);  // at power-on and after the reset
  EXPECT_GE(seen["SYNC"], 8);
  EXPECT_GE(seen["PDO1 (rx)"], 8 * 7);
  EXPECT_GE(seen["PDO1 (tx)"], 8 * 7);
  EXPECT_GE(seen["Default-SDO (rx)"], 7 * 25);
  EXPECT_EQ(seen["Default-SDO (rx)"], seen["Default-SDO (tx)"]);
  EXPECT_GE(seen["NMT Error Control: Operational"], 1);  // heartbeat
  EXPECT_GE(seen["EMCY"], 1);
  EXPECT_EQ(seen["Malformed"], 0);
}

}  // namespace
}  // namespace hndp::bridge::test
