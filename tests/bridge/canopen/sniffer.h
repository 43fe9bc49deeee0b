// Records every frame on an in-process bus as "ID#HEX" strings (candump
// notation without timestamp), for byte-exact assertions.
#pragma once

#include <string>
#include <vector>

#include "hndp/bridge/candump_log.h"
#include "hndp/bridge/inproc_bus.h"

namespace hndp::bridge::test {

inline std::string Text(const CanFrame& f) {
  char buf[256];
  FormatCandumpLine(f, 0, "x", buf, sizeof buf);
  return std::string(buf).substr(std::string("(0.000000) x ").size());
}

struct Sniffer final : BusNode {
  explicit Sniffer(InProcBus& bus) { bus.Attach(this); }
  void OnFrame(const CanFrame& f, int64_t) override {
    lines.push_back(Text(f));
    frames.push_back(f);
  }
  void OnTime(int64_t) override {}
  // Index of the first occurrence of each `want` in order (-1 if the
  // sequence is not a subsequence of what was seen).
  bool HasInOrder(const std::vector<std::string>& want, std::string* missing) const {
    size_t k = 0;
    for (const auto& l : lines)
      if (k < want.size() && l == want[k]) ++k;
    if (k == want.size()) return true;
    *missing = want[k];
    return false;
  }
  std::vector<std::string> lines;
  std::vector<CanFrame> frames;
};

}  // namespace hndp::bridge::test
