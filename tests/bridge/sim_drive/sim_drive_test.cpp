// The simulated CiA 402 drive on its own: frames in, frames out, time passed
// in. Firmware-like: no heap, no OS calls (checked on the object file).
#include "hndp/bridge/sim_drive.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <set>
#include <string>

#include "alloc_counter.h"
#include "canopen/sniffer.h"

namespace hndp::bridge::test {
namespace {

using namespace canopen;
using cia402::State;

struct Outbox final : FrameSink {
  void Emit(const CanFrame& f) override {
    if (n < static_cast<int>(frames.size())) frames[static_cast<size_t>(n++)] = f;
  }
  std::string Last() const { return n ? Text(frames[static_cast<size_t>(n - 1)]) : ""; }
  std::array<CanFrame, 256> frames{};
  int n = 0;
};

struct Drive {
  Drive() : drive(Params(), &out) {
    drive.PowerOn(0);
    drive.OnTime(5 * kNsPerMs);  // boot-up sent
  }
  static SimDriveParams Params() {
    SimDriveParams p;
    p.node_id = 9;
    p.initial_position = 1000;
    p.max_velocity = 100000;
    p.max_acceleration = 1000000;
    p.quick_stop_deceleration = 200000;
    return p;
  }
  std::string Sdo(const CanFrame& f) {
    drive.OnFrame(f, now);
    return out.Last();
  }
  void Sync() {
    now += 10 * kNsPerMs;
    drive.OnTime(now);
    drive.OnFrame(SyncFrame(), now);
  }
  void Rpdo(int32_t target, uint16_t cw) {
    uint8_t d[6];
    PutU32(d, static_cast<uint32_t>(target));
    PutU16(d + 4, cw);
    drive.OnFrame(CanFrame::Classic(0x209, d, 6), now);
  }
  // Configures CSP at 10 ms with the mapping the master uses and enables.
  void Put(const CanFrame& f) { drive.OnFrame(f, now); }  // no strings: allocation-free
  void Enable() {
    Put(SdoDownloadRequest(9, 0x6060, 0, 8, 1));
    Put(SdoDownloadRequest(9, 0x60C2, 1, 10, 1));
    Put(SdoDownloadRequest(9, 0x1400, 1, 0x80000209, 4));
    Put(SdoDownloadRequest(9, 0x1600, 0, 0, 1));
    Put(SdoDownloadRequest(9, 0x1600, 1, 0x607A0020, 4));
    Put(SdoDownloadRequest(9, 0x1600, 2, 0x60400010, 4));
    Put(SdoDownloadRequest(9, 0x1600, 0, 2, 1));
    Put(SdoDownloadRequest(9, 0x1400, 2, 1, 1));
    Put(SdoDownloadRequest(9, 0x1400, 1, 0x209, 4));
    Put(SdoDownloadRequest(9, 0x1800, 1, 0x80000189, 4));
    Put(SdoDownloadRequest(9, 0x1A00, 0, 0, 1));
    Put(SdoDownloadRequest(9, 0x1A00, 1, 0x60640020, 4));
    Put(SdoDownloadRequest(9, 0x1A00, 2, 0x60410010, 4));
    Put(SdoDownloadRequest(9, 0x1A00, 0, 2, 1));
    Put(SdoDownloadRequest(9, 0x1800, 2, 1, 1));
    Put(SdoDownloadRequest(9, 0x1800, 1, 0x189, 4));
    drive.OnFrame(NmtFrame(NmtCommand::kStart, 9), now);
    Put(SdoDownloadRequest(9, 0x6040, 0, 0x06, 2));
    Put(SdoDownloadRequest(9, 0x6040, 0, 0x07, 2));
    Put(SdoDownloadRequest(9, 0x6040, 0, 0x0F, 2));
  }
  Outbox out;
  SimDrive drive;
  int64_t now = 5 * kNsPerMs;
};

TEST(SimDrive, BootsUpAndServesSdo) {
  Drive d;
  EXPECT_EQ(Text(d.out.frames[0]), "709#00");
  EXPECT_EQ(d.drive.state(), State::kSwitchOnDisabled);
  EXPECT_EQ(d.Sdo(SdoUploadRequest(9, 0x1000, 0)), "589#4300100092010200");
  EXPECT_EQ(d.Sdo(SdoUploadRequest(9, 0x6064, 0)), "589#43646000E8030000");  // 1000 counts
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x6060, 0, 8, 1)), "589#6060600000000000");
  EXPECT_EQ(d.Sdo(SdoUploadRequest(9, 0x6061, 0)), "589#4F61600008000000");
}

TEST(SimDrive, AbortsWhatItDoesNotSupportWithTheRightCodes) {
  Drive d;
  const uint8_t seg[8] = {0x21, 0x00, 0x10, 0x00, 0x20, 0, 0, 0};  // segmented download initiate
  EXPECT_EQ(d.Sdo(CanFrame::Classic(0x609, seg, 8)), "589#8000100001000405");        // 0x05040001
  EXPECT_EQ(d.Sdo(SdoUploadRequest(9, 0x2000, 0)), "589#8000200000000206");          // no object
  EXPECT_EQ(d.Sdo(SdoUploadRequest(9, 0x60C2, 5)), "589#80C2600511000906");          // no sub-index
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x6064, 0, 1, 4)), "589#8064600002000106");  // read only
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x6060, 0, 1, 1)),
            "589#8060600030000906");  // PP mode: value
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x6060, 0, 8, 2)), "589#8060600010000706");  // wrong length
  // Remapping an enabled PDO, mapping an unmappable object.
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x1600, 0, 0, 1)), "589#8000160022000008");
  d.Sdo(SdoDownloadRequest(9, 0x1400, 1, 0x80000209, 4));
  d.Sdo(SdoDownloadRequest(9, 0x1600, 0, 0, 1));
  EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, 0x1600, 1, 0x60640020, 4)), "589#8000160141000406");
}

// Every writable scalar object: sub-index 0 only, its own size only (or unsized),
// and the value lands where an upload reads it back.
TEST(SimDrive, WritableScalarsCheckSubIndexAndSizeAndReadBack) {
  struct Object {
    uint16_t index;
    int bytes;
    uint32_t value;
  };
  const Object objects[] = {{0x1006, 4, 10000}, {0x1017, 2, 50},    {0x6040, 2, 0x06},
                            {0x6060, 1, 8},     {0x6065, 4, 1234},  {0x6066, 2, 77},
                            {0x607A, 4, 4321},  {0x6085, 4, 300000}};
  auto reply = [](uint8_t cmd, uint16_t index, uint8_t sub, uint32_t data) {
    char s[32];
    std::snprintf(s, sizeof s, "589#%02X%02X%02X%02X%02X%02X%02X%02X", cmd, index & 0xFF,
                  index >> 8, sub, data & 0xFF, (data >> 8) & 0xFF, (data >> 16) & 0xFF,
                  data >> 24);
    return std::string(s);
  };
  const uint8_t upload_cmd[] = {0, 0x4F, 0x4B, 0, 0x43};  // expedited upload, by size
  for (const Object& o : objects) {
    SCOPED_TRACE(o.index);
    Drive d;
    EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, o.index, 1, o.value, o.bytes)),
              reply(0x80, o.index, 1, kAbortNoSubindex));
    const int wrong = o.bytes == 4 ? 2 : 4;
    EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, o.index, 0, o.value, wrong)),
              reply(0x80, o.index, 0, kAbortLength));
    EXPECT_EQ(d.Sdo(SdoDownloadRequest(9, o.index, 0, o.value, o.bytes)),
              reply(0x60, o.index, 0, 0));
    EXPECT_EQ(d.Sdo(SdoUploadRequest(9, o.index, 0)),
              reply(upload_cmd[o.bytes], o.index, 0, o.value));
  }
}

TEST(SimDrive, FollowsCspTargetsWithinItsLimitsAndReportsBySync) {
  Drive d;
  d.Enable();
  ASSERT_EQ(d.drive.state(), State::kOperationEnabled);
  d.Rpdo(1500, 0x0F);
  d.Sync();  // latches 1500; TPDO still shows 1000
  EXPECT_EQ(Text(d.out.frames[static_cast<size_t>(d.out.n - 1)]), "189#E80300003712");
  for (int i = 0; i < 20; ++i) {
    d.Rpdo(1500, 0x0F);
    d.Sync();
  }
  EXPECT_EQ(d.drive.position(), 1500);
  // A far target: the speed is limited to max_velocity (100000 counts/s = 1000 per 10 ms).
  d.Rpdo(100000, 0x0F);
  d.Sync();
  int32_t prev = d.drive.position();
  double fastest = 0;
  for (int i = 0; i < 30; ++i) {
    d.Rpdo(100000, 0x0F);
    d.Sync();
    fastest = std::max(fastest, static_cast<double>(d.drive.position() - prev));
    prev = d.drive.position();
  }
  EXPECT_NEAR(fastest, 1000.0, 1.0);
}

TEST(SimDrive, QuickStopRampsDownAndStaysInQuickStopActive) {
  Drive d;
  d.Enable();
  for (int i = 0; i < 40; ++i) {
    d.Rpdo(1000 + 1000 * (i + 1), 0x0F);
    d.Sync();
  }
  ASSERT_NEAR(d.drive.velocity(), 100000, 1);
  d.Rpdo(0, 0x02);
  d.Sync();  // latched
  EXPECT_EQ(d.drive.state(), State::kQuickStopActive);
  int syncs = 0;
  while (d.drive.velocity() != 0 && syncs < 100) {
    d.Rpdo(0, 0x02);
    d.Sync();
    ++syncs;
  }
  // 100000 counts/s at 200000 counts/s^2: 0.5 s = 50 periods of 10 ms.
  EXPECT_EQ(syncs, 50);
  EXPECT_EQ(d.drive.state(), State::kQuickStopActive);
  EXPECT_EQ(d.drive.statusword() & 0x6F, 0x07);
}

TEST(SimDrive, HeartbeatEmcyAndOwnFollowingErrorWindow) {
  Drive d;
  d.Sdo(SdoDownloadRequest(9, 0x1017, 0, 100, 2));
  const int before = d.out.n;
  for (int64_t t = d.now; t <= d.now + 1000 * kNsPerMs; t += kNsPerMs) d.drive.OnTime(t);
  EXPECT_EQ(d.out.n - before, 10);    // 10 heartbeats per second
  EXPECT_EQ(d.out.Last(), "709#7F");  // pre-operational
  d.drive.InjectStopHeartbeat(true);
  const int n = d.out.n;
  for (int64_t t = d.now + 1000 * kNsPerMs; t <= d.now + 2000 * kNsPerMs; t += kNsPerMs)
    d.drive.OnTime(t);
  EXPECT_EQ(d.out.n, n);

  Drive e;
  e.Enable();
  e.Sdo(SdoDownloadRequest(9, 0x6065, 0, 100, 4));
  e.Sdo(SdoDownloadRequest(9, 0x6066, 0, 20, 2));
  e.drive.InjectFreezePosition(true);
  for (int i = 0; i < 5 && e.drive.state() != State::kFault; ++i) {
    e.Rpdo(1500, 0x0F);
    e.Sync();
  }
  EXPECT_EQ(e.drive.state(), State::kFault);
  EXPECT_EQ(e.drive.error_code(), kEmcyFollowingError);
  bool emcy = false;
  for (int i = 0; i < e.out.n; ++i)
    emcy |= Text(e.out.frames[static_cast<size_t>(i)]) == "089#1186210000000000";
  EXPECT_TRUE(emcy);
}

TEST(SimDrive, NmtStopIgnoresPdosAndResetNodeBootsAgain) {
  Drive d;
  d.Enable();
  d.drive.OnFrame(NmtFrame(NmtCommand::kStop, 9), d.now);
  const uint32_t syncs = d.drive.syncs_seen();
  d.Sync();
  EXPECT_EQ(d.drive.syncs_seen(), syncs);
  d.drive.OnFrame(NmtFrame(NmtCommand::kResetNode, 0), d.now);  // broadcast
  EXPECT_EQ(d.drive.nmt_state(), 0x00);
  d.drive.OnTime(d.now + 10 * kNsPerMs);
  EXPECT_EQ(d.out.Last(), "709#00");
  EXPECT_EQ(d.drive.state(), State::kSwitchOnDisabled);
  EXPECT_EQ(d.drive.mode(), 0);
}

TEST(SimDrive, RunsWithoutAllocating) {
  Drive d;
  hndp::test::AllocationScope scope;
  d.Enable();
  d.Put(SdoDownloadRequest(9, 0x1017, 0, 10, 2));
  for (int i = 0; i < 200; ++i) {
    d.Rpdo(1000 + 10 * i, 0x0F);
    d.Sync();
  }
  d.drive.InjectEmcy(kEmcyOverCurrent, d.now);
  d.Put(SdoDownloadRequest(9, 0x6040, 0, 0x80, 2));
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(d.drive.state(), State::kSwitchOnDisabled);  // the work really happened
  EXPECT_GT(d.out.n, 200);
}

TEST(SimDrive, ObjectFileReferencesNoOsOrHeapFunctions) {
  FILE* p = popen(
      ("nm -u --format=just-symbols " + std::string(HNDP_SIM_DRIVE_OBJECT) + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[512];
  std::set<std::string> syms;
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    syms.insert(s);
  }
  ASSERT_EQ(pclose(p), 0) << "nm failed";
  // Allowed: libm, memory copies, stack protector, sanitizer hooks in sanitizer builds.
  const std::set<std::string> allowed = {
      "lround",   "pow",  "sqrt",  "memcpy", "memset",           "memmove",
      "copysign", "fabs", "floor", "ceil",   "__stack_chk_fail", "_GLOBAL_OFFSET_TABLE_"};
  for (const auto& s : syms) {
    if (s.rfind("__asan", 0) == 0 || s.rfind("__ubsan", 0) == 0 || s.rfind("__sanitizer", 0) == 0)
      continue;
    if (s.find("hndp") != std::string::npos) continue;  // our own code (cia402, canopen helpers)
    if (s.find("__cxxabiv1") != std::string::npos) continue;  // RTTI of the FrameSink interface
    EXPECT_TRUE(allowed.count(s)) << "sim drive references '" << s << "'";
  }
  EXPECT_FALSE(syms.count("malloc"));
  EXPECT_FALSE(syms.count("_Znwm"));
}

}  // namespace
}  // namespace hndp::bridge::test
