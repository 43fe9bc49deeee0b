#include "hndp/trainer/driver/scene_seeds.h"

#include <algorithm>

namespace hndp::trainer::driver {
namespace {

// A seed: 1 to 19 decimal digits (every such number fits in 64 bits).
uint64_t ParseSeed(const std::string& digits, const std::string& item) {
  if (digits.empty() || digits.size() > 19 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw SceneSeedError("item '" + item +
                         "' is not a seed (0 to 9999999999999999999) or a range A-B");
  uint64_t v = 0;
  for (char c : digits) v = v * 10 + uint64_t(c - '0');
  return v;
}

std::string RangeText(uint64_t first, uint64_t last) {
  return first == last ? std::to_string(first) : std::to_string(first) + "-" + std::to_string(last);
}

}  // namespace

std::vector<uint64_t> ParseSceneSeeds(const std::string& text) {
  SeedRange named{1, 0};
  if (text == "validation") named = kValidationSeeds;
  if (text == "test") named = kTestSeeds;
  std::vector<SeedRange> ranges;
  if (named.first <= named.last) {
    ranges.push_back(named);
  } else {
    if (text.empty()) throw SceneSeedError("empty (give test, validation or seeds like 3,7-9)");
    size_t start = 0;
    uint64_t total = 0;
    while (start <= text.size()) {
      size_t end = text.find(',', start);
      if (end == std::string::npos) end = text.size();
      const std::string item = text.substr(start, end - start);
      const size_t dash = item.find('-');
      SeedRange r;
      r.first = ParseSeed(item.substr(0, dash), item);
      r.last = dash == std::string::npos ? r.first : ParseSeed(item.substr(dash + 1), item);
      if (r.last < r.first) throw SceneSeedError("range '" + item + "' runs backwards");
      // The count before any list is built: a typed range has a ceiling.
      const uint64_t n = r.last - r.first;
      if (n >= kMaxSceneSeeds || total + n + 1 > kMaxSceneSeeds)
        throw SceneSeedError("more than " + std::to_string(kMaxSceneSeeds) + " scenes (item '" +
                             item + "')");
      total += n + 1;
      ranges.push_back(r);
      start = end + 1;
    }
  }
  std::vector<uint64_t> seeds;
  for (const SeedRange& r : ranges)
    for (uint64_t s = r.first;; ++s) {
      seeds.push_back(s);
      if (s == r.last) break;
    }
  std::vector<uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
  if (twice != sorted.end())
    throw SceneSeedError("seed " + std::to_string(*twice) + " is listed twice");
  return seeds;
}

std::string SceneSeedsText(const std::vector<uint64_t>& seeds) {
  std::string out;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + RangeText(seeds[i], seeds[j]);
    i = j + 1;
  }
  return out;
}

size_t CountValidationSeeds(const std::vector<uint64_t>& seeds) {
  return size_t(std::count_if(seeds.begin(), seeds.end(),
                              [](uint64_t s) { return kValidationReserve.Contains(s); }));
}

}  // namespace hndp::trainer::driver
