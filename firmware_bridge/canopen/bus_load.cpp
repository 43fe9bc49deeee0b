#include "hndp/bridge/bus_load.h"

namespace hndp::bridge {

int WorstCaseFrameBits(int bytes, bool extended) {
  const int g = extended ? 54 : 34;
  return 8 * bytes + g + 13 + (g + 8 * bytes - 1) / 4;
}

BusLoad EstimateBusLoad(const BusConfig& c, double rate_hz) {
  BusLoad l;
  const int n = c.joints;
  l.bits_per_cycle = n * WorstCaseFrameBits(6) + WorstCaseFrameBits(0) + n * WorstCaseFrameBits(6);
  const double heartbeats = c.heartbeat_ms > 0 ? n * 1000.0 / c.heartbeat_ms : 0.0;
  l.bits_per_second = l.bits_per_cycle * rate_hz + heartbeats * WorstCaseFrameBits(1);
  l.load = c.bitrate > 0 ? l.bits_per_second / c.bitrate : 1e9;
  return l;
}

}  // namespace hndp::bridge
