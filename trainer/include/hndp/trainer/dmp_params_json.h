// DMP parameter files (read by `hndp dmp rollout`, written by `hndp dmp fit`).
// Field names are those of the NDP golden files (tests/data/dmp_golden), so a
// golden file is itself a valid parameter file:
//   dof, n_basis, substeps (S), a_x, a_z, tau, w [dof][n_basis], goal, y0, dy0 [dof]
// plus optional
//   forcing "scaled" (default) | "unscaled", points (T), substeps_per_point (l).
// S = T * l always. With neither T nor l given: T = S, l = 1. With one given,
// the other is S divided by it (must divide exactly). Unknown fields are ignored.
// Errors are one line naming the file and field.
#pragma once

#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/trainer/demo_csv.h"  // FileFormatError

namespace hndp::trainer {

struct DmpParams {
  DmpSettings settings;
  std::vector<double> w;     // [dof][n_basis]
  std::vector<double> goal;  // [dof]
  std::vector<double> y0;    // [dof]
  std::vector<double> dy0;   // [dof]
};

// Throws FileFormatError "P.json: field 'w': ...".
DmpParams ReadDmpParamsJson(const std::string& path);
DmpParams ParseDmpParamsJson(const std::string& text, const std::string& source);

std::string DmpParamsToJson(const DmpParams& p);
// Atomic (temp file + rename).
void WriteDmpParamsJson(const std::string& path, const DmpParams& p);

const char* ForcingModeName(ForcingMode m);  // "scaled" | "unscaled"

}  // namespace hndp::trainer
