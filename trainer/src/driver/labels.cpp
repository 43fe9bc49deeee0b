#include "hndp/trainer/driver/labels.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "hndp/io/read_file.h"
#include "hndp/trainer/byte_order_mark.h"

namespace hndp::trainer::driver {
namespace {

std::string Trim(std::string s) {
  auto sp = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!s.empty() && sp(s.back())) s.pop_back();
  size_t i = 0;
  while (i < s.size() && sp(s[i])) ++i;
  return s.substr(i);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool ParseInt(const std::string& s, int* v) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  *v = std::stoi(s);
  return true;
}

}  // namespace

std::vector<Label> ParseLabelsCsv(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& region_names) {
  std::vector<Label> labels;
  std::stringstream in(WithoutByteOrderMark(text));
  std::string line;
  int n = 0;
  bool header = false, has_run = false;
  auto fail = [&](const std::string& what) -> void {
    throw LabelsError(source + ":" + std::to_string(n) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++n;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells = Split(line);
    if (!header) {
      std::string h;
      for (auto& c : cells) {
        std::transform(c.begin(), c.end(), c.begin(),
                       [](unsigned char ch) { return std::tolower(ch); });
        h += (h.empty() ? "" : ",") + c;
      }
      if (h == "region,round,success,run")
        has_run = true;
      else if (h != "region,round,success")
        fail("header must be 'region,round,success' or 'region,round,success,run', got '" + line +
             "'");
      header = true;
      continue;
    }
    const size_t want = has_run ? 4 : 3;
    if (cells.size() != want)
      fail("expected " + std::to_string(want) + " columns, got " + std::to_string(cells.size()));
    Label l;
    l.line = n;
    int id = -1;
    for (size_t i = 0; i < region_names.size(); ++i)
      if (region_names[i] == cells[0]) id = int(i);
    if (id < 0 && ParseInt(cells[0], &id) && id >= int(region_names.size())) id = -1;
    if (id < 0) {
      std::string known = region_names.empty()
                              ? "none"
                              : region_names.front() + " .. " + region_names.back() + " or 0.." +
                                    std::to_string(region_names.size() - 1);
      fail("unknown region '" + cells[0] + "' (known: " + known + ")");
    }
    l.region = id;
    if (!ParseInt(cells[1], &l.round))
      fail("round must be a non-negative integer, got '" + cells[1] + "'");
    std::string s = cells[2];
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char ch) { return std::tolower(ch); });
    if (s == "1" || s == "true" || s == "yes")
      l.success = true;
    else if (s == "0" || s == "false" || s == "no")
      l.success = false;
    else
      fail("success must be 1/0, true/false or yes/no, got '" + cells[2] + "'");
    if (has_run) {
      l.run = cells[3];
      if (l.run.empty()) fail("run id is empty");
    }
    labels.push_back(l);
  }
  if (!header) throw LabelsError(source + ": empty (expected the header 'region,round,success')");
  return labels;
}

std::vector<Label> ReadLabelsCsv(const std::string& path,
                                 const std::vector<std::string>& region_names) {
  std::string text;
  const std::string why = hndp::io::TryReadFile(path, hndp::io::kMaxTextFileBytes, &text);
  if (!why.empty()) throw LabelsError(why);
  return ParseLabelsCsv(text, path, region_names);
}

}  // namespace hndp::trainer::driver
