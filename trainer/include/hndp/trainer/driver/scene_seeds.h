// The evaluation protocol's scene seeds (docs/TASKS.md, "Evaluation
// protocol"): which simulated scenes of the held-out locations tune the
// project and which report its figures.
//
// A scene seed draws one scene (camera, light, object jitter; writing: the
// writer) at held-out location `seed % regions`. Two named sets, disjoint:
//   validation  seeds 0-99: presets, A/B tests, early stopping, the per-round
//               test curve. Every figure tuned so far used seeds below 100
//               (`--scene-seed 0`, 20-30 scenes), so they count as validation.
//   test        seeds 100000-100099: the reported figures; nothing tunes on
//               them. Whole reserved ranges: 0-99999 validation, 100000-199999 test.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"

namespace hndp::trainer::driver {

struct SeedRange {
  uint64_t first = 0, last = 0;  // inclusive
  bool Contains(uint64_t s) const { return s >= first && s <= last; }
};

// The named sets, and the ranges reserved for each (later sets grow inside them).
inline constexpr SeedRange kValidationSeeds{0, 99};
inline constexpr SeedRange kTestSeeds{100000, 100099};
inline constexpr SeedRange kValidationReserve{0, 99999};
inline constexpr SeedRange kTestReserve{100000, 199999};

// Ceiling on the scenes one list may name (an eval of 10000 scenes is hours).
inline constexpr size_t kMaxSceneSeeds = 10000;

struct SceneSeedError : hndp::InputError {
  using hndp::InputError::InputError;
};

// "test", "validation", or a comma-separated list of seeds and inclusive
// ranges ("100000-100099", "3,5,7-9"); decimal digits only, ranges ascending,
// no seed twice, at most kMaxSceneSeeds in all (checked before any list is
// built). Throws SceneSeedError naming the item.
std::vector<uint64_t> ParseSceneSeeds(const std::string& text);

// "100000-100099" / "3, 5, 7-9": a list written back as ranges (the report's name of it).
std::string SceneSeedsText(const std::vector<uint64_t>& seeds);

// How many of `seeds` fall in the validation reserve (a list meant to report
// a figure should have none).
size_t CountValidationSeeds(const std::vector<uint64_t>& seeds);

}  // namespace hndp::trainer::driver
