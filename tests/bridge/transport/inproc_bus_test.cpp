#include "hndp/bridge/inproc_bus.h"

#include <gtest/gtest.h>

#include <memory>

#include "canopen/sniffer.h"

namespace hndp::bridge::test {
namespace {

CanFrame F(uint32_t id, uint8_t b) { return CanFrame::Classic(id, &b, 1); }

std::vector<std::string> Drain(InProcPort* p, Clock& clock) {
  std::vector<std::string> out;
  CanFrame f;
  while (p->Receive(&f, clock.Now(), clock)) out.push_back(Text(f));
  return out;
}

// A node that answers every frame 0x100 with 0x101 (like an SDO server).
struct Echo final : BusNode {
  explicit Echo(InProcBus& b) : port(b.Attach(this)) {}
  void OnFrame(const CanFrame& f, int64_t) override {
    if (f.id == 0x100) port->Send(F(0x101, f.data[0]));
  }
  void OnTime(int64_t) override {}
  InProcPort* port;
};

TEST(InProcBus, DeliversToEveryOtherPortInSendOrder) {
  auto bus = std::make_unique<InProcBus>();
  VirtualClock clock;
  bus->DriveWith(clock);
  InProcPort* a = bus->AddEndpoint();
  InProcPort* b = bus->AddEndpoint();
  Echo echo(*bus);
  InProcPort* c = bus->AddEndpoint();
  a->Send(F(0x100, 1));
  a->Send(F(0x200, 2));
  b->Send(F(0x100, 3));
  EXPECT_TRUE(Drain(a, clock) == (std::vector<std::string>{"101#01", "100#03", "101#03"}));
  // b hears the echo of its own frame (only the sender itself is skipped).
  EXPECT_TRUE(Drain(b, clock) ==
              (std::vector<std::string>{"100#01", "101#01", "200#02", "101#03"}));
  // The echo answers right after the frame it reacts to is delivered to everyone.
  EXPECT_TRUE(Drain(c, clock) ==
              (std::vector<std::string>{"100#01", "101#01", "200#02", "100#03", "101#03"}));
  EXPECT_EQ(bus->frames_on_bus(), 5u);
}

TEST(InProcBus, InjectsLossDelayAndCorruptionDeterministically) {
  auto run = [](uint32_t seed) {
    auto bus = std::make_unique<InProcBus>();
    VirtualClock clock;
    bus->DriveWith(clock);
    InProcPort* tx = bus->AddEndpoint();
    InProcPort* rx = bus->AddEndpoint();
    LinkFaults lf;
    lf.loss_probability = 0.3;
    lf.corrupt_probability = 0.2;
    lf.seed = seed;
    bus->SetFaults(rx, lf);
    for (int i = 0; i < 400; ++i) tx->Send(F(0x123, static_cast<uint8_t>(i)));
    return Drain(rx, clock);
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);  // same seed, same faults
  EXPECT_NE(a, c);
  EXPECT_GT(a.size(), 240u);  // ~70% of 400 arrive
  EXPECT_LT(a.size(), 320u);

  auto bus = std::make_unique<InProcBus>();
  VirtualClock clock;
  bus->DriveWith(clock);
  InProcPort* tx = bus->AddEndpoint();
  InProcPort* rx = bus->AddEndpoint();
  LinkFaults delay;
  delay.id_mask = 0x7FF;
  delay.id_match = 0x181;  // only this id is late
  delay.delay_ns = 5 * kNsPerMs;
  bus->SetFaults(rx, delay);
  tx->Send(F(0x181, 1));
  tx->Send(F(0x182, 2));
  EXPECT_TRUE(Drain(rx, clock) == std::vector<std::string>{"182#02"});
  clock.SleepUntil(clock.Now() + 4 * kNsPerMs);
  EXPECT_TRUE(Drain(rx, clock).empty());
  clock.SleepUntil(clock.Now() + 1 * kNsPerMs);
  EXPECT_TRUE(Drain(rx, clock) == std::vector<std::string>{"181#01"});
  bus->DropNext(0x182, 1);
  tx->Send(F(0x182, 3));
  tx->Send(F(0x182, 4));
  EXPECT_TRUE(Drain(rx, clock) == std::vector<std::string>{"182#04"});
}

TEST(InProcBus, CorruptionFlipsExactlyOneBit) {
  auto bus = std::make_unique<InProcBus>();
  VirtualClock clock;
  bus->DriveWith(clock);
  InProcPort* tx = bus->AddEndpoint();
  InProcPort* rx = bus->AddEndpoint();
  LinkFaults lf;
  lf.corrupt_probability = 1.0;
  bus->SetFaults(rx, lf);
  const uint8_t d[4] = {0, 0, 0, 0};
  for (int i = 0; i < 50; ++i) tx->Send(CanFrame::Classic(0x10, d, 4));
  CanFrame f;
  int n = 0;
  while (rx->Receive(&f, clock.Now(), clock)) {
    ++n;
    EXPECT_EQ(__builtin_popcount(GetU32(f.data)), 1);
  }
  EXPECT_EQ(n, 50);
}

TEST(InProcBus, BusOffRefusesSendsAndReportsWithErrorFrames) {
  auto bus = std::make_unique<InProcBus>();
  VirtualClock clock;
  bus->DriveWith(clock);
  InProcPort* a = bus->AddEndpoint();
  InProcPort* b = bus->AddEndpoint();
  bus->InjectBusOff(a, 10 * kNsPerMs);
  EXPECT_EQ(a->Send(F(0x1, 1)), TxStatus::kBusOff);
  CanFrame f;
  ASSERT_TRUE(a->Receive(&f, clock.Now(), clock));
  ASSERT_TRUE(f.error());
  EXPECT_TRUE(DecodeErrorFrame(f).bus_off);
  EXPECT_EQ(a->bus_state(), CanBusState::kBusOff);
  clock.SleepUntil(clock.Now() + 10 * kNsPerMs);
  ASSERT_TRUE(a->Receive(&f, clock.Now(), clock));
  EXPECT_TRUE(DecodeErrorFrame(f).restarted);
  EXPECT_EQ(a->bus_state(), CanBusState::kErrorActive);
  EXPECT_EQ(a->Send(F(0x1, 1)), TxStatus::kSent);
  EXPECT_TRUE(b->Receive(&f, clock.Now(), clock));
}

TEST(InProcBus, ReceiveWaitsOnTheClockUntilTheDeadline) {
  auto bus = std::make_unique<InProcBus>();
  VirtualClock clock(100);
  bus->DriveWith(clock);
  InProcPort* a = bus->AddEndpoint();
  CanFrame f;
  EXPECT_FALSE(a->Receive(&f, 100 + 3 * kNsPerMs, clock));
  EXPECT_EQ(clock.Now(), 100 + 3 * kNsPerMs);
}

}  // namespace
}  // namespace hndp::bridge::test
