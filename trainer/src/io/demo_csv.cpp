#include "hndp/trainer/demo_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "hndp/dmp.h"
#include "hndp/io/decimal.h"
#include "hndp/io/quoted.h"
#include "hndp/io/read_file.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/byte_order_mark.h"

namespace hndp::trainer {
namespace {

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(',', start);
    out.push_back(Trim(line.substr(start, end == std::string::npos ? end : end - start)));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

bool IsBlank(const std::string& line) { return Trim(line).empty(); }

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Demo ParseDemoCsv(const std::string& text, const std::string& source) {
  std::istringstream in(WithoutByteOrderMark(text));
  std::string line;
  int line_no = 0;
  // Header: first non-blank line.
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (!IsBlank(line)) {
      header = SplitCommas(line);
      break;
    }
  }
  if (header.empty()) {
    throw FileFormatError(source + ": empty file (expected a header 't,j1,...,jD')");
  }
  const std::string where = source + ":" + std::to_string(line_no) + ": ";
  const bool rollout = header[0] == "k";
  if (header[0] != "t" && !rollout) {
    throw FileFormatError(where + "header must start with column 't' (time in s), found " +
                          hndp::io::Quoted(header[0]));
  }
  // Columns kept: all after t, or only y_* of a rollout CSV.
  Demo demo;
  demo.source = source;
  std::vector<int> keep;
  for (size_t c = 1; c < header.size(); ++c) {
    if (header[c].empty()) {
      throw FileFormatError(where + "header column " + std::to_string(c + 1) + " has no name");
    }
    if (rollout && header[c].rfind("y_", 0) != 0) continue;
    keep.push_back(static_cast<int>(c));
    demo.joints.push_back(header[c]);
  }
  if (keep.empty()) {
    throw FileFormatError(where + "no joint columns: expected header 't,j1,...,jD'");
  }
  // Before any row is read: a 10^6-column header was parsed whole first.
  if (keep.size() > static_cast<size_t>(kMaxDmpDof)) {
    throw FileFormatError(where + std::to_string(keep.size()) + " joint columns; a demo has 1.." +
                          std::to_string(kMaxDmpDof));
  }
  std::vector<double> row(header.size());
  while (std::getline(in, line)) {
    ++line_no;
    if (IsBlank(line)) continue;
    const std::string at = source + ":" + std::to_string(line_no) + ": ";
    const std::vector<std::string> cells = SplitCommas(line);
    if (cells.size() != header.size()) {
      throw FileFormatError(at + "expected " + std::to_string(header.size()) + " columns, found " +
                            std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      const std::string col = "column " + std::to_string(c + 1) + " " + hndp::io::Quoted(header[c]);
      double v = 0;
      if (!hndp::io::ParseDecimal(cell, &v)) {
        throw FileFormatError(at + col + " is not a finite decimal number (" +
                              hndp::io::Quoted(cell) + ")");
      }
      row[c] = v;
    }
    if (!demo.t.empty() && !(row[0] > demo.t.back())) {
      throw FileFormatError(at + header[0] + " = " + Fmt(row[0]) +
                            " is not greater than the previous " + header[0] + " = " +
                            Fmt(demo.t.back()) + " (time must increase strictly)");
    }
    demo.t.push_back(row[0]);
    for (int c : keep) demo.q.push_back(row[c]);
  }
  if (demo.rows() < 3) {
    throw FileFormatError(source + ": " + std::to_string(demo.rows()) +
                          " data rows; a demo needs at least 3");
  }
  return demo;
}

Demo ReadDemoCsv(const std::string& path) {
  std::string text;
  const std::string why = hndp::io::TryReadFile(path, hndp::io::kMaxTextFileBytes, &text);
  if (!why.empty()) throw FileFormatError(why);
  return ParseDemoCsv(text, path);
}

std::vector<double> SampleDemo(const Demo& demo, const std::vector<double>& s) {
  const int D = demo.dof(), R = demo.rows();
  const double t0 = demo.t.front(), span = demo.duration();
  std::vector<double> out(s.size() * D);
  int seg = 0;  // demo.t[seg] <= t < demo.t[seg+1]; s is usually increasing
  for (size_t j = 0; j < s.size(); ++j) {
    const double t = t0 + std::clamp(s[j], 0.0, 1.0) * span;
    if (t < demo.t[seg]) seg = 0;
    while (seg + 2 < R && demo.t[seg + 1] <= t) ++seg;
    const double a = demo.t[seg], b = demo.t[seg + 1];
    const double u = std::clamp((t - a) / (b - a), 0.0, 1.0);
    for (int d = 0; d < D; ++d) {
      out[j * D + d] = (1 - u) * demo.at(seg, d) + u * demo.at(seg + 1, d);
    }
  }
  return out;
}

std::vector<double> ResampleDemo(const Demo& demo, int points) {
  std::vector<double> s(points);
  for (int j = 0; j < points; ++j) s[j] = static_cast<double>(j + 1) / points;
  return SampleDemo(demo, s);
}

void WriteDemoCsv(const std::string& path, const std::vector<std::string>& joints,
                  const std::vector<double>& t, const std::vector<double>& q) {
  std::string out = "t";
  for (const auto& j : joints) out += "," + j;
  out += "\n";
  char buf[40];
  for (size_t r = 0; r < t.size(); ++r) {
    std::snprintf(buf, sizeof buf, "%.6f", t[r]);
    out += buf;
    for (size_t d = 0; d < joints.size(); ++d) {
      std::snprintf(buf, sizeof buf, ",%.10g", q[r * joints.size() + d]);
      out += buf;
    }
    out += "\n";
  }
  WriteFileAtomically(path, out);
}

}  // namespace hndp::trainer
