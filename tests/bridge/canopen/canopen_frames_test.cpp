// CANopen/CiA 402 encoding and decoding against the byte layouts of CiA 301/402.
#include <gtest/gtest.h>

#include "hndp/bridge/canopen.h"
#include "hndp/bridge/cia402.h"
#include "sniffer.h"

namespace hndp::bridge::test {
namespace {

using namespace canopen;

TEST(CanopenFrames, NmtSyncAndSdoRequests) {
  EXPECT_EQ(Text(NmtFrame(NmtCommand::kResetNode, 5)), "000#8105");
  EXPECT_EQ(Text(NmtFrame(NmtCommand::kStart, 0)), "000#0100");
  EXPECT_EQ(Text(SyncFrame()), "080#");
  EXPECT_EQ(Text(SdoDownloadRequest(3, 0x6060, 0, 8, 1)), "603#2F60600008000000");
  EXPECT_EQ(Text(SdoDownloadRequest(3, 0x6040, 0, 0x0F, 2)), "603#2B4060000F000000");
  EXPECT_EQ(Text(SdoDownloadRequest(3, 0x1006, 0, 1000, 4)), "603#23061000E8030000");
  EXPECT_EQ(Text(SdoUploadRequest(3, 0x6064, 0)), "603#4064600000000000");
}

TEST(CanopenFrames, ParsesSdoRepliesAndAborts) {
  const uint8_t up[8] = {0x43, 0x64, 0x60, 0x00, 0x78, 0x56, 0x34, 0x12};
  SdoReply r = ParseSdoReply(CanFrame::Classic(0x583, up, 8), 3);
  EXPECT_EQ(r.kind, SdoReplyKind::kUploadOk);
  EXPECT_EQ(r.index, 0x6064);
  EXPECT_EQ(r.value, 0x12345678u);
  EXPECT_EQ(r.bytes, 4);
  const uint8_t up1[8] = {0x4F, 0x61, 0x60, 0x00, 0x08, 0xAA, 0xBB, 0xCC};
  r = ParseSdoReply(CanFrame::Classic(0x583, up1, 8), 3);
  EXPECT_EQ(r.value, 8u);  // only the indicated byte
  const uint8_t ab[8] = {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06};
  r = ParseSdoReply(CanFrame::Classic(0x583, ab, 8), 3);
  EXPECT_EQ(r.kind, SdoReplyKind::kAbort);
  EXPECT_EQ(r.value, 0x06020000u);
  EXPECT_STREQ(SdoAbortText(r.value), "object does not exist in the object dictionary");
  EXPECT_EQ(ParseSdoReply(CanFrame::Classic(0x584, ab, 8), 3).kind, SdoReplyKind::kNotSdo);
  const uint8_t seg[8] = {0x41, 0x08, 0x10, 0x00, 0x10, 0, 0, 0};  // segmented upload initiate
  EXPECT_EQ(ParseSdoReply(CanFrame::Classic(0x583, seg, 8), 3).kind, SdoReplyKind::kUnexpected);
}

TEST(CanopenFrames, SdoServerResponsesHaveTheCia301BytesAndParseBack) {
  EXPECT_EQ(Text(SdoDownloadResponse(3, 0x6040, 0)), "583#6040600000000000");
  // Size indicated by n; the unused bytes are zero, not the value's upper bytes.
  EXPECT_EQ(Text(SdoUploadResponse(3, 0x6061, 0, 0xAABBCC08u, 1)), "583#4F61600008000000");
  EXPECT_EQ(Text(SdoUploadResponse(3, 0x6041, 0, 0x1237, 2)), "583#4B41600037120000");
  EXPECT_EQ(Text(SdoUploadResponse(3, 0x1018, 4, 0x123456, 3)), "583#4718100456341200");
  EXPECT_EQ(Text(SdoUploadResponse(3, 0x6064, 0, 0x12345678u, 4)), "583#4364600078563412");
  for (int bytes = 1; bytes <= 4; ++bytes) {
    const SdoReply r = ParseSdoReply(SdoUploadResponse(7, 0x607A, 2, 0xFFFFFFFFu, bytes), 7);
    EXPECT_EQ(r.kind, SdoReplyKind::kUploadOk) << bytes;
    EXPECT_EQ(r.index, 0x607A);
    EXPECT_EQ(r.sub, 2);
    EXPECT_EQ(r.bytes, bytes);
    EXPECT_EQ(r.value, bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1);
  }
  const SdoReply ok = ParseSdoReply(SdoDownloadResponse(7, 0x6060, 0), 7);
  EXPECT_EQ(ok.kind, SdoReplyKind::kDownloadOk);
  EXPECT_EQ(ok.index, 0x6060);
  EXPECT_EQ(ParseSdoReply(SdoDownloadResponse(7, 0x6060, 0), 8).kind, SdoReplyKind::kNotSdo);
}

TEST(CanopenFrames, EmcyRoundTripAndText) {
  Emcy e;
  e.node = 4;
  e.code = 0x8611;
  e.error_register = 0x21;
  const CanFrame f = EmcyFrame(e);
  EXPECT_EQ(Text(f), "084#1186210000000000");
  Emcy back;
  ASSERT_TRUE(ParseEmcy(f, &back));
  EXPECT_EQ(back.node, 4);
  EXPECT_EQ(back.code, 0x8611);
  EXPECT_STREQ(EmcyText(0x8611), "following error");
  EXPECT_STREQ(EmcyText(0x2311), "current");  // class fallback
  EXPECT_FALSE(ParseEmcy(SyncFrame(), &back));
}

TEST(Cia402, StatuswordDecodingUsesTheStandardMasks) {
  using cia402::State;
  EXPECT_EQ(cia402::DecodeStatusword(0x0250), State::kSwitchOnDisabled);  // with bit 4 and remote
  EXPECT_EQ(cia402::DecodeStatusword(0x0231), State::kReadyToSwitchOn);
  EXPECT_EQ(cia402::DecodeStatusword(0x0233), State::kSwitchedOn);
  EXPECT_EQ(cia402::DecodeStatusword(0x1237), State::kOperationEnabled);
  EXPECT_EQ(cia402::DecodeStatusword(0x0217), State::kQuickStopActive);
  EXPECT_EQ(cia402::DecodeStatusword(0x0208), State::kFault);
  EXPECT_EQ(cia402::DecodeStatusword(0x021F), State::kFaultReactionActive);
  for (int s = 0; s < 8; ++s)
    EXPECT_EQ(cia402::DecodeStatusword(cia402::StatuswordFor(static_cast<State>(s))),
              static_cast<State>(s));
}

TEST(Cia402, ControlwordTransitions) {
  using cia402::NextState;
  using cia402::State;
  EXPECT_EQ(NextState(State::kSwitchOnDisabled, 0x06, 0), State::kReadyToSwitchOn);
  EXPECT_EQ(NextState(State::kSwitchOnDisabled, 0x0F, 0),
            State::kSwitchOnDisabled);  // needs shutdown first
  EXPECT_EQ(NextState(State::kReadyToSwitchOn, 0x07, 0x06), State::kSwitchedOn);
  EXPECT_EQ(NextState(State::kSwitchedOn, 0x0F, 0x07), State::kOperationEnabled);
  EXPECT_EQ(NextState(State::kOperationEnabled, 0x02, 0x0F), State::kQuickStopActive);
  EXPECT_EQ(NextState(State::kOperationEnabled, 0x07, 0x0F), State::kSwitchedOn);
  EXPECT_EQ(NextState(State::kOperationEnabled, 0x00, 0x0F), State::kSwitchOnDisabled);
  EXPECT_EQ(NextState(State::kQuickStopActive, 0x00, 0x02), State::kSwitchOnDisabled);
  EXPECT_EQ(NextState(State::kFault, 0x80, 0x80), State::kFault);  // no edge
  EXPECT_EQ(NextState(State::kFault, 0x80, 0x00), State::kSwitchOnDisabled);
  EXPECT_EQ(NextState(State::kFault, 0x0F, 0x00), State::kFault);
}

}  // namespace
}  // namespace hndp::bridge::test
