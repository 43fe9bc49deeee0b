// candump log files (`candump -l` format), readable by can-utils (log2asc,
// canplayer) and Wireshark/tshark:
//
//   (1700000000.123456) can0 601#2F60600008000000     classic data frame
//   (1700000000.123456) can0 080#                     no payload (SYNC)
//   (1700000000.123456) can0 123#R                    remote frame
//   (1700000000.123456) can0 12345678#DEAD            29-bit id (8 hex digits)
//   (1700000000.123456) can0 123##1DEADBEEF           CAN FD, flags nibble (1 = BRS, 2 = ESI)
//   (1700000000.123456) can0 20000080#0000000000000000 error frame (CAN_ERR_FLAG in the id)
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hndp/bridge/can_endpoint.h"
#include "hndp/io/atomic_file.h"

namespace hndp::bridge {

// One line without the newline; returns its length (buf needs >= 200 bytes).
int FormatCandumpLine(const CanFrame& f, int64_t time_ns, const char* iface, char* buf, int size);
// Parses one line. On failure returns false and a reason in *error.
bool ParseCandumpLine(const std::string& line, CanFrame* f, int64_t* time_ns, std::string* iface,
                      std::string* error);

// Writes to a temp file beside `path` and puts it in place on Close()
// (hndp/io/atomic_file.h): a crash never leaves a truncated log under the
// final name.
class CandumpWriter {
 public:
  CandumpWriter() = default;
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  bool Open(const std::string& path, const std::string& iface, std::string* error);
  void Write(const CanFrame& f, int64_t time_ns);  // time: wall clock [ns since epoch]
  bool Close(std::string* error);
  uint64_t lines() const { return lines_; }

 private:
  io::AtomicFile file_;
  std::string iface_;
  uint64_t lines_ = 0;
};

struct CandumpRecord {
  int64_t time_ns = 0;
  std::string iface;
  CanFrame frame;
};
// Reads a whole log; error names "file:line: reason".
bool ReadCandumpLog(const std::string& path, std::vector<CandumpRecord>* out, std::string* error);

// Decorator: passes frames through and records every frame sent and
// received to a candump log (wall-clock timestamps = log start + bus time).
class LoggingEndpoint final : public CanEndpoint {
 public:
  LoggingEndpoint(CanEndpoint& inner, CandumpWriter& log, Clock& clock);
  TxStatus Send(const CanFrame& frame) override;
  bool Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) override;
  CanBusState bus_state() const override { return inner_.bus_state(); }
  const EndpointCounters& counters() const override { return inner_.counters(); }

 private:
  int64_t Stamp();
  CanEndpoint& inner_;
  CandumpWriter& log_;
  Clock& clock_;
  int64_t wall0_ = 0, mono0_ = 0;
};

}  // namespace hndp::bridge
