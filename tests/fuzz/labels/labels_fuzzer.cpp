// libFuzzer target: the operator's success labels (`hndp train --round k
// --labels L.csv`) parsed by ParseLabelsCsv (what ReadLabelsCsv calls on the
// file's bytes), against 18 region names as the scooping task has. A bad file
// must end in LabelsError; every label accepted names a known region.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "hndp/trainer/driver/labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace d = hndp::trainer::driver;
  static const std::vector<std::string> regions = [] {
    std::vector<std::string> r;
    for (int i = 0; i < 18; ++i) r.push_back((i < 10 ? "train-0" : "train-") + std::to_string(i));
    return r;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const d::Label& l : d::ParseLabelsCsv(text, "labels.csv", regions))
      if (l.region < 0 || l.region >= int(regions.size()) || l.round < 0 || l.line < 1)
        std::abort();
  } catch (const d::LabelsError&) {
  }
  return 0;
}
