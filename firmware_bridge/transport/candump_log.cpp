#include "hndp/bridge/candump_log.h"

#include <linux/can.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>

namespace hndp::bridge {

namespace {

const char kHex[] = "0123456789ABCDEF";

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

int FormatCandumpLine(const CanFrame& f, int64_t t, const char* iface, char* buf, int size) {
  if (t < 0) t = 0;
  int n = std::snprintf(buf, static_cast<size_t>(size), "(%lld.%06lld) %s ",
                        static_cast<long long>(t / 1000000000),
                        static_cast<long long>((t / 1000) % 1000000), iface);
  auto put = [&](char c) {
    if (n < size - 1) buf[n++] = c;
  };
  uint32_t id = f.id;
  int digits = 3;
  if (f.error()) {
    id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
    digits = 8;
  } else if (f.extended()) {
    id &= CAN_EFF_MASK;
    digits = 8;
  } else {
    id &= CAN_SFF_MASK;
  }
  for (int i = digits - 1; i >= 0; --i) put(kHex[(id >> (4 * i)) & 0xF]);
  put('#');
  if (f.fd()) {
    put('#');
    put(kHex[((f.flags & CanFrame::kFdBrs) ? CANFD_BRS : 0) |
             ((f.flags & CanFrame::kFdEsi) ? CANFD_ESI : 0)]);
  } else if (f.remote()) {
    put('R');
    if (f.len > 0) put(kHex[f.len & 0xF]);
    buf[n] = '\0';
    return n;
  }
  for (int i = 0; i < f.len; ++i) {
    put(kHex[f.data[i] >> 4]);
    put(kHex[f.data[i] & 0xF]);
  }
  buf[n] = '\0';
  return n;
}

bool ParseCandumpLine(const std::string& line, CanFrame* out, int64_t* time_ns, std::string* iface,
                      std::string* error) {
  CanFrame f;
  size_t p = 0;
  auto fail = [&](const std::string& why) {
    *error = why;
    return false;
  };
  if (line.empty() || line[0] != '(') return fail("expected '(' timestamp at column 1");
  const size_t close = line.find(')');
  if (close == std::string::npos) return fail("missing ')' after the timestamp");
  const std::string ts = line.substr(1, close - 1);
  const size_t dot = ts.find('.');
  if (dot == std::string::npos || dot == 0 || ts.size() - dot - 1 != 6)
    return fail("timestamp '" + ts + "' is not sec.usec (6 digits)");
  int64_t sec = 0, usec = 0;
  for (size_t i = 0; i < ts.size(); ++i) {
    if (i == dot) continue;
    if (ts[i] < '0' || ts[i] > '9') return fail("timestamp '" + ts + "' is not a number");
    (i < dot ? sec : usec) = (i < dot ? sec : usec) * 10 + (ts[i] - '0');
  }
  *time_ns = sec * 1000000000 + usec * 1000;
  p = close + 1;
  while (p < line.size() && line[p] == ' ') ++p;
  const size_t sp = line.find(' ', p);
  if (sp == std::string::npos || sp == p) return fail("missing interface name");
  *iface = line.substr(p, sp - p);
  p = sp + 1;
  std::string frame = line.substr(p);
  while (!frame.empty() && (frame.back() == '\r' || frame.back() == ' ')) frame.pop_back();
  const size_t hash = frame.find('#');
  if (hash == std::string::npos) return fail("missing '#' in frame '" + frame + "'");
  if (hash != 3 && hash != 8)
    return fail("CAN id '" + frame.substr(0, hash) + "' must have 3 or 8 hex digits");
  uint32_t id = 0;
  for (size_t i = 0; i < hash; ++i) {
    const int v = HexValue(frame[i]);
    if (v < 0) return fail("CAN id '" + frame.substr(0, hash) + "' is not hexadecimal");
    id = (id << 4) | static_cast<uint32_t>(v);
  }
  if (hash == 8) {
    if (id & CAN_ERR_FLAG) {
      f.flags |= CanFrame::kError;
      id &= CAN_ERR_MASK;
    } else {
      f.flags |= CanFrame::kExtended;
      if (id > CAN_EFF_MASK) return fail("extended id above 0x1FFFFFFF");
    }
  } else if (id > CAN_SFF_MASK) {
    return fail("standard id above 0x7FF");
  }
  f.id = id;
  size_t d = hash + 1;
  int max = kCanMaxData;
  if (d < frame.size() && frame[d] == '#') {
    f.flags |= CanFrame::kFd;
    max = kCanFdMaxData;
    if (d + 1 >= frame.size()) return fail("CAN FD frame without flags nibble");
    const int fl = HexValue(frame[d + 1]);
    if (fl < 0) return fail("CAN FD flags nibble is not hexadecimal");
    if (fl & CANFD_BRS) f.flags |= CanFrame::kFdBrs;
    if (fl & CANFD_ESI) f.flags |= CanFrame::kFdEsi;
    d += 2;
  } else if (d < frame.size() && (frame[d] == 'R' || frame[d] == 'r')) {
    f.flags |= CanFrame::kRemote;
    if (d + 1 < frame.size()) {
      const int l = HexValue(frame[d + 1]);
      if (l < 0 || l > 8) return fail("remote frame length must be 0..8");
      f.len = static_cast<uint8_t>(l);
    }
    *out = f;
    return true;
  }
  std::string hex;
  for (size_t i = d; i < frame.size(); ++i)
    if (frame[i] != '.') hex += frame[i];  // cansend allows '.' separators
  if (hex.size() % 2) return fail("odd number of hex digits in payload '" + hex + "'");
  const int n = static_cast<int>(hex.size() / 2);
  if (n > max)
    return fail("payload of " + std::to_string(n) + " bytes exceeds " + std::to_string(max));
  if (f.fd() && CanFdRoundUpLength(n) != n)
    return fail("CAN FD payload length " + std::to_string(n) + " is not a valid FD length");
  for (int i = 0; i < n; ++i) {
    const int hi = HexValue(hex[2 * i]), lo = HexValue(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return fail("payload '" + hex + "' is not hexadecimal");
    f.data[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  f.len = static_cast<uint8_t>(n);
  f.timestamp_ns = *time_ns;
  *out = f;
  return true;
}

CandumpWriter::~CandumpWriter() {
  std::string ignored;
  Close(&ignored);
}

bool CandumpWriter::Open(const std::string& path, const std::string& iface, std::string* error) {
  iface_ = iface;
  lines_ = 0;
  return file_.Open(path, error);
}

void CandumpWriter::Write(const CanFrame& f, int64_t t) {
  if (!file_.is_open()) return;
  char line[256];
  const int n = FormatCandumpLine(f, t, iface_.c_str(), line, sizeof line);
  line[n] = '\n';
  file_.Write(line, static_cast<size_t>(n) + 1);
  ++lines_;
}

bool CandumpWriter::Close(std::string* error) {
  if (!file_.is_open()) return true;
  return file_.Commit(error);
}

bool ReadCandumpLog(const std::string& path, std::vector<CandumpRecord>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  std::string line, why;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty()) continue;
    CandumpRecord r;
    if (!ParseCandumpLine(line, &r.frame, &r.time_ns, &r.iface, &why)) {
      *error = path + ":" + std::to_string(no) + ": " + why;
      return false;
    }
    out->push_back(std::move(r));
  }
  return true;
}

LoggingEndpoint::LoggingEndpoint(CanEndpoint& inner, CandumpWriter& log, Clock& clock)
    : inner_(inner), log_(log), clock_(clock) {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  wall0_ = static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  mono0_ = clock.Now();
}

int64_t LoggingEndpoint::Stamp() { return wall0_ + (clock_.Now() - mono0_); }

TxStatus LoggingEndpoint::Send(const CanFrame& frame) {
  const TxStatus s = inner_.Send(frame);
  if (s == TxStatus::kSent || s == TxStatus::kQueued) log_.Write(frame, Stamp());
  return s;
}

bool LoggingEndpoint::Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) {
  if (!inner_.Receive(out, deadline_ns, clock)) return false;
  log_.Write(*out, Stamp());
  return true;
}

}  // namespace hndp::bridge
