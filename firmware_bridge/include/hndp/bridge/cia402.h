// CiA 402 drive profile: the power state machine (controlword 0x6040,
// statusword 0x6041) and the objects used for cyclic synchronous position.
#pragma once

#include <cstdint>

namespace hndp::bridge::cia402 {

// Objects (index; sub 0 unless noted).
inline constexpr uint16_t kDeviceType = 0x1000;     // u32, 0x00020192 = servo drive, profile 402
inline constexpr uint16_t kErrorRegister = 0x1001;  // u8
inline constexpr uint16_t kCyclePeriod = 0x1006;    // u32 [us]
inline constexpr uint16_t kHeartbeatTime = 0x1017;  // u16 [ms], producer
inline constexpr uint16_t kRpdo1Comm = 0x1400;      // :1 COB-ID u32, :2 transmission type u8
inline constexpr uint16_t kRpdo1Map = 0x1600;       // :0 count, :1.. 0xIIIISSLL
inline constexpr uint16_t kTpdo1Comm = 0x1800;
inline constexpr uint16_t kTpdo1Map = 0x1A00;
inline constexpr uint16_t kErrorCode = 0x603F;              // u16
inline constexpr uint16_t kControlword = 0x6040;            // u16
inline constexpr uint16_t kStatusword = 0x6041;             // u16
inline constexpr uint16_t kModesOfOperation = 0x6060;       // i8
inline constexpr uint16_t kModesDisplay = 0x6061;           // i8
inline constexpr uint16_t kPositionActual = 0x6064;         // i32 [counts]
inline constexpr uint16_t kFollowingErrorWindow = 0x6065;   // u32 [counts], 0xFFFFFFFF = off
inline constexpr uint16_t kFollowingErrorTimeout = 0x6066;  // u16 [ms]
inline constexpr uint16_t kTargetPosition = 0x607A;         // i32 [counts]
inline constexpr uint16_t kQuickStopDeceleration = 0x6085;  // u32 [counts/s^2]
inline constexpr uint16_t kInterpolationPeriod =
    0x60C2;  // :1 value u8, :2 exponent i8 (s = v*10^e)

inline constexpr uint32_t kDeviceTypeServo = 0x00020192;
inline constexpr int8_t kModeCyclicSyncPosition = 8;

// Controlword commands.
inline constexpr uint16_t kCwShutdown = 0x0006;
inline constexpr uint16_t kCwSwitchOn = 0x0007;
inline constexpr uint16_t kCwEnableOperation = 0x000F;
inline constexpr uint16_t kCwDisableVoltage = 0x0000;
inline constexpr uint16_t kCwQuickStop = 0x0002;
inline constexpr uint16_t kCwFaultReset = 0x0080;

enum class State : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,
};
const char* StateName(State s);

// Statusword -> state (masks 0x4F / 0x6F, CiA 402 table 30).
State DecodeStatusword(uint16_t sw);
// The statusword bits a drive in `s` shows (bits 0-3, 5, 6; plus 4 "voltage enabled").
uint16_t StatuswordFor(State s);

// Statusword flag bits beyond the state.
inline constexpr uint16_t kSwWarning = 1 << 7;
inline constexpr uint16_t kSwRemote = 1 << 9;
inline constexpr uint16_t kSwTargetReached = 1 << 10;
inline constexpr uint16_t kSwFollowing = 1 << 12;  // CSP: drive follows the target
inline constexpr uint16_t kSwFollowingError = 1 << 13;

// Next state of the power state machine for a controlword (fault reset is
// edge-triggered: pass the previous controlword).
State NextState(State s, uint16_t controlword, uint16_t previous_controlword);

}  // namespace hndp::bridge::cia402
