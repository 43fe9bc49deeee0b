// SocketCAN on a real or virtual interface. Needs a kernel with CAN and an
// interface: HNDP_CAN_IFACE (default vcan0). Skips with the reason otherwise.
#include "hndp/bridge/socketcan.h"
#include "hndp/bridge/tx_retry_queue.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace hndp::bridge {
namespace {

std::string Iface() {
  const char* e = std::getenv("HNDP_CAN_IFACE");
  return e ? e : "vcan0";
}

// Skips unless the kernel has CAN and the interface exists.
#define REQUIRE_CAN()                                                                    \
  do {                                                                                   \
    std::string why;                                                                     \
    if (!SocketCanEndpoint::KernelHasCan(&why)) GTEST_SKIP() << "no SocketCAN: " << why; \
    if (if_nametoindex(Iface().c_str()) == 0)                                            \
      GTEST_SKIP() << "no CAN interface '" << Iface()                                    \
                   << "' (ip link add dev vcan0 type vcan && ip link set up vcan0, "     \
                      "or set HNDP_CAN_IFACE)";                                          \
  } while (0)

TEST(SocketCan, OpenFailsWithANamedErrorWithoutCanOrInterface) {
  SocketCanEndpoint ep;
  std::string err;
  EXPECT_FALSE(ep.Open("nosuchcan9", {}, &err));
  EXPECT_EQ(err.rfind("nosuchcan9: ", 0), 0u) << err;
  std::string why;
  if (!SocketCanEndpoint::KernelHasCan(&why)) {
    EXPECT_NE(err.find("socket(PF_CAN, SOCK_RAW, CAN_RAW)"), std::string::npos) << err;
  } else {
    EXPECT_NE(err.find("no such CAN interface"), std::string::npos) << err;
  }
}

TEST(SocketCan, ClassicAndFdFramesLoopBackWithTimestamps) {
  REQUIRE_CAN();
  SocketCanOptions o;
  o.fd = true;
  SocketCanEndpoint tx, rx;
  std::string err;
  ASSERT_TRUE(tx.Open(Iface(), o, &err)) << err;
  ASSERT_TRUE(rx.Open(Iface(), o, &err)) << err;
  const uint8_t d[8] = {0x2F, 0x60, 0x60, 0, 8, 0, 0, 0};
  ASSERT_EQ(tx.Send(CanFrame::Classic(0x601, d, 8)), TxStatus::kSent);
  CanFrame fd;
  fd.id = 0x123;
  fd.flags = CanFrame::kFd | CanFrame::kFdBrs;
  fd.len = 12;
  for (int i = 0; i < 12; ++i) fd.data[i] = static_cast<uint8_t>(i);
  ASSERT_EQ(tx.Send(fd), TxStatus::kSent);
  MonotonicClock clock;
  CanFrame f;
  ASSERT_TRUE(rx.Receive(&f, clock.Now() + 100 * kNsPerMs, clock));
  EXPECT_EQ(f.id, 0x601u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(std::memcmp(f.data, d, 8), 0);
  EXPECT_GT(f.timestamp_ns, 0);
  ASSERT_TRUE(rx.Receive(&f, clock.Now() + 100 * kNsPerMs, clock));
  EXPECT_TRUE(f.fd());
  EXPECT_EQ(f.len, 12);
  EXPECT_FALSE(rx.Receive(&f, clock.Now() + 5 * kNsPerMs, clock));  // poll timeout
}

TEST(SocketCan, FiltersSelectFrames) {
  REQUIRE_CAN();
  SocketCanOptions o;
  o.filter_count = 1;
  o.filter_id[0] = 0x580;
  o.filter_mask[0] = 0x780;  // SDO replies only
  SocketCanEndpoint tx, rx;
  std::string err;
  ASSERT_TRUE(tx.Open(Iface(), {}, &err)) << err;
  ASSERT_TRUE(rx.Open(Iface(), o, &err)) << err;
  const uint8_t b = 0;
  tx.Send(CanFrame::Classic(0x701, &b, 1));
  tx.Send(CanFrame::Classic(0x581, &b, 1));
  MonotonicClock clock;
  CanFrame f;
  ASSERT_TRUE(rx.Receive(&f, clock.Now() + 100 * kNsPerMs, clock));
  EXPECT_EQ(f.id, 0x581u);
  EXPECT_FALSE(rx.Receive(&f, clock.Now() + 5 * kNsPerMs, clock));
}

}  // namespace
}  // namespace hndp::bridge

namespace hndp::bridge {
namespace {

// The ENOBUFS policy itself runs here without a CAN interface.
TEST(TxRetryQueue, NewestTargetWinsAndTheQueueIsBounded) {
  TxRetryQueue q;
  uint8_t d[4] = {1, 0, 0, 0};
  EXPECT_EQ(q.Push(CanFrame::Classic(0x201, d, 4)), TxRetryQueue::Result::kQueued);
  EXPECT_EQ(q.Push(CanFrame::Classic(0x202, d, 4)), TxRetryQueue::Result::kQueued);
  d[0] = 2;
  EXPECT_EQ(q.Push(CanFrame::Classic(0x201, d, 4)), TxRetryQueue::Result::kReplaced);
  EXPECT_EQ(q.size(), 2);
  EXPECT_EQ(q.front().id, 0x201u);  // keeps its place on the bus
  EXPECT_EQ(q.front().data[0], 2);  // with the newest content
  for (uint32_t id = 0x300; q.size() < TxRetryQueue::kCapacity; ++id)
    EXPECT_EQ(q.Push(CanFrame::Classic(id, d, 4)), TxRetryQueue::Result::kQueued);
  EXPECT_EQ(q.Push(CanFrame::Classic(0x700, d, 4)), TxRetryQueue::Result::kDroppedOldest);
  EXPECT_EQ(q.size(), TxRetryQueue::kCapacity);
  EXPECT_EQ(q.front().id, 0x202u);  // 0x201 was the oldest
}

}  // namespace
}  // namespace hndp::bridge
