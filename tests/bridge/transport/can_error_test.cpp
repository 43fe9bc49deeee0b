// Error frames as the kernel builds them (linux/can/error.h layout).
#include "hndp/bridge/can_error.h"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace hndp::bridge {
namespace {

CanFrame Err(uint32_t cls, uint8_t ctrl = 0, uint8_t tec = 0, uint8_t rec = 0) {
  CanFrame f;
  f.flags = CanFrame::kError;
  f.id = cls;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  f.data[6] = tec;
  f.data[7] = rec;
  return f;
}

TEST(CanError, DecodesBusOffPassiveAndNoAck) {
  CanErrorInfo e = DecodeErrorFrame(Err(CAN_ERR_BUSOFF));
  EXPECT_TRUE(e.bus_off);
  EXPECT_EQ(e.state, CanBusState::kBusOff);
  e = DecodeErrorFrame(Err(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 136, 0));
  EXPECT_TRUE(e.error_passive);
  EXPECT_EQ(e.state, CanBusState::kErrorPassive);
  EXPECT_EQ(e.tx_errors, 136);
  e = DecodeErrorFrame(Err(CAN_ERR_ACK | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_TRUE(e.no_ack);
  EXPECT_EQ(e.state, CanBusState::kErrorWarning);
  char buf[200];
  EXPECT_STREQ(DescribeError(e, buf, sizeof buf),
               "error-warning; no ACK (is any drive powered and on the bus?)");
  e = DecodeErrorFrame(Err(CAN_ERR_BUSOFF | CAN_ERR_CNT, 0, 255, 3));
  EXPECT_STREQ(DescribeError(e, buf, sizeof buf), "bus-off; tx errors 255, rx errors 3");
  e = DecodeErrorFrame(Err(CAN_ERR_RESTARTED));
  EXPECT_TRUE(e.restarted);
  EXPECT_EQ(e.state, CanBusState::kErrorActive);
  e = DecodeErrorFrame(Err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  EXPECT_TRUE(e.controller_overflow);
}

}  // namespace
}  // namespace hndp::bridge
