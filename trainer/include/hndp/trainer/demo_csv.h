// Demonstrations as CSV files: header `t,j1..jD` (any joint names), one row per
// sample, t in seconds strictly increasing, any length (>= 3 rows) and rate.
// Also reads the rollout CSV written by `hndp dmp rollout` (header
// `k,y_0..y_{D-1},dy_..,ddy_..`; only the y columns, k used as time) so a
// global policy's trajectory can be fed back as a coupling target.
// Errors are one line naming file and line: "demo.csv:12: column 3 'j2' is not a number ('x')".
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"

namespace hndp::trainer {

// Bad input file: the message is one line, starting with the file name.
struct FileFormatError : hndp::InputError {
  using hndp::InputError::InputError;
};

struct Demo {
  std::string source;               // file name used in messages
  std::vector<std::string> joints;  // column names after t
  std::vector<double> t;            // [rows] seconds
  std::vector<double> q;            // [rows][dof] row-major, rad

  int dof() const { return static_cast<int>(joints.size()); }
  int rows() const { return static_cast<int>(t.size()); }
  double at(int row, int joint) const { return q[static_cast<size_t>(row) * dof() + joint]; }
  double duration() const { return t.back() - t.front(); }
};

// Throws FileFormatError (missing file, empty, bad header, wrong column count,
// non-numbers, NaN/Inf, non-increasing t, fewer than 3 rows).
Demo ReadDemoCsv(const std::string& path);
// Same from text; `source` names it in messages.
Demo ParseDemoCsv(const std::string& text, const std::string& source);

// Positions at normalised times s in [0, 1] (0 = first sample, 1 = last) by
// linear interpolation; result [s.size()][dof].
std::vector<double> SampleDemo(const Demo& demo, const std::vector<double>& s);

// The DMP targets: T points at normalised time j/T, j = 1..T (point j of a
// T-point rollout; the first sample is y0 at time 0). Result [T][dof].
std::vector<double> ResampleDemo(const Demo& demo, int points);

// Writes `t,<joints>` CSV atomically (temp file + rename). q is [t.size()][joints.size()].
void WriteDemoCsv(const std::string& path, const std::vector<std::string>& joints,
                  const std::vector<double>& t, const std::vector<double>& q);

}  // namespace hndp::trainer
