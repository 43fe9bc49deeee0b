// The operator's success labels for one round on the robot (`hndp train
// --round k --labels L.csv`). CSV with a header, one row per execution:
//
//   region,round,success[,run]
//   train-03,2,1,run-0007
//
// region: a training region's name or its 0-based id; round: the round the
// execution belongs to; success: 1/0, true/false, yes/no; run: the recording's
// run id (optional; without it the rows of round k are matched to the
// recording's runs in order). Blank lines and lines starting with '#' are skipped.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"

namespace hndp::trainer::driver {

// "L.csv:4: unknown region 'train-99' (known: train-00 .. train-17)".
struct LabelsError : hndp::InputError {
  using hndp::InputError::InputError;
};

struct Label {
  int line = 0;    // 1-based line in the file
  int region = 0;  // index into the known region names
  int round = 0;
  bool success = false;
  std::string run;  // empty = match by order
};

// Parses `text` (named `source` in errors) against the training regions' names.
std::vector<Label> ParseLabelsCsv(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& region_names);
std::vector<Label> ReadLabelsCsv(const std::string& path,
                                 const std::vector<std::string>& region_names);

}  // namespace hndp::trainer::driver
