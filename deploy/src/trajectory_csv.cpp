#include "hndp/deploy/trajectory_csv.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hndp/io/decimal.h"
#include "hndp/io/error.h"
#include "hndp/io/input_range.h"
#include "hndp/io/quoted.h"
#include "hndp/io/read_file.h"

namespace hndp::deploy {

CsvTrajectory ReadTrajectoryCsv(const std::string& path, int dof, double k_period) {
  // One regular file under the text ceiling: a FIFO would wait for a writer forever.
  std::string text;
  if (const std::string why = io::TryReadFile(path, io::kMaxTextFileBytes, &text); !why.empty())
    throw InputError(why);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line))
    throw InputError(path + ":1: empty file (expected a header 't,j1..' or 'k,q_0..')");
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) header.push_back(c);
  }
  if (header.empty() || (header[0] != "t" && header[0] != "k"))
    throw InputError(path + ":1: first column must be 't' (seconds) or 'k' (point index), got " +
                     io::Quoted(header.empty() ? "" : header[0]));
  const bool timed = header[0] == "t";
  if (static_cast<int>(header.size()) - 1 != dof)
    throw InputError(path + ":1: " + std::to_string(header.size() - 1) +
                     " joint columns, the bus config has " + std::to_string(dof) + " joints");
  CsvTrajectory t;
  t.dof = dof;
  std::vector<double> times;
  int no = 1;
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    int col = 0;
    std::vector<double> row;
    while (std::getline(ss, cell, ',')) {
      double v = 0;
      if (!io::ParseDecimal(cell, &v))  // decimal only: strtod also reads hex, inf and nan
        throw InputError(
            path + ":" + std::to_string(no) + ": column " + std::to_string(col + 1) + " " +
            io::Quoted(col < static_cast<int>(header.size()) ? header[static_cast<size_t>(col)]
                                                             : "?") +
            " is not a finite decimal number (" + io::Quoted(cell) + ")");
      row.push_back(v);
      ++col;
    }
    if (col != dof + 1)
      throw InputError(path + ":" + std::to_string(no) + ": " + std::to_string(col) +
                       " columns, expected " + std::to_string(dof + 1));
    if (t.points >= kMaxCsvPoints)
      throw InputError(path + ":" + std::to_string(no) + ": more than " +
                       std::to_string(kMaxCsvPoints) + " trajectory points");
    times.push_back(row[0]);
    for (int j = 0; j < dof; ++j)
      t.q.push_back(static_cast<float>(row[static_cast<size_t>(j + 1)]));
    ++t.points;
  }
  if (t.points < 2)
    throw InputError(path + ": need at least 2 trajectory points, got " + std::to_string(t.points));
  t.period = timed ? times[1] - times[0] : k_period;
  if (!(t.period > 0)) throw InputError(path + ":3: time must increase ('t' column)");
  if (timed && (t.period < kMinPeriod || t.period > kMaxPeriod))
    throw InputError(path + ":3: time step " + io::ShortNumber(t.period) + " s: must be in [" +
                     io::ShortNumber(kMinPeriod) + ", " + io::ShortNumber(kMaxPeriod) + "] s");
  if (timed) {
    for (int i = 1; i < t.points; ++i) {
      if (std::fabs((times[static_cast<size_t>(i)] - times[static_cast<size_t>(i - 1)]) -
                    t.period) > 1e-6 * std::max(1.0, t.period * 1e3))
        throw InputError(
            path + ":" + std::to_string(i + 2) + ": time step " +
            std::to_string(times[static_cast<size_t>(i)] - times[static_cast<size_t>(i - 1)]) +
            " s differs from the first step " + std::to_string(t.period) +
            " s (uniform sampling required)");
    }
  }
  return t;
}

}  // namespace hndp::deploy
