// Recording folder writer and reader (deploy/include/hndp/recording.h,
// format in docs/RECORDING.md). JSON through nlohmann/json (header only);
// CSV by hand so that every bad cell can be reported by file, line and column.
#include "hndp/recording.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/fnv1a.h"
#include "hndp/io/atomic_file.h"
#include "hndp/io/input_range.h"
#include "hndp/io/read_file.h"
#include "hndp/io/utc_clock.h"
#include "hndp/version.h"

namespace hndp {
namespace {

using json = nlohmann::json;
using Code = RecordingErrorCode;

RecordingError Err(Code code, std::string message) {
  return RecordingError{code, std::move(message)};
}
RecordingError Ok() { return RecordingError{}; }

std::string Hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

bool ParseHex64(const std::string& s, uint64_t* out) {
  std::string t = s.rfind("0x", 0) == 0 ? s.substr(2) : s;
  if (t.empty() || t.size() > 16) return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 16);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// `rel` (which exists) resolved after symlinks lies inside `dir` resolved;
// a missing file is left to the reader's "missing" error.
bool ResolvesInside(const std::string& dir, const std::string& rel) {
  char root[PATH_MAX], full[PATH_MAX];
  if (!::realpath(dir.c_str(), root)) return true;
  if (!::realpath((dir + "/" + rel).c_str(), full)) return errno == ENOENT;
  const size_t n = std::strlen(root);
  return std::strncmp(full, root, n) == 0 && (n == 1 || full[n] == '/');
}

bool IsDir(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Through the project's one whole-file reader (hndp/io/read_file.h): a FIFO
// or device inside a recording is refused, not waited on. 1 GiB: the largest
// stream CSV the ceilings allow (2e6 cycles) stays under it.
RecordingError ReadAll(const std::string& path, std::string* out) {
  if (!Exists(path)) return Err(Code::kMissingFile, path + ": missing");
  const std::string why = io::TryReadFile(path, std::size_t(1) << 30, out);
  return why.empty() ? Ok() : Err(Code::kIoError, why);
}

// Any failure is an io error naming the file (hndp/io/atomic_file.h).
RecordingError WriteAtomic(const std::string& path, const std::string& data) {
  const std::string why = io::TryWriteFileAtomic(path, data);
  return why.empty() ? Ok() : Err(Code::kIoError, why);
}

void RemoveTree(const std::string& dir) {
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      const std::string p = dir + "/" + n;
      if (IsDir(p))
        RemoveTree(p);
      else
        ::unlink(p.c_str());
    }
    ::closedir(d);
  }
  ::rmdir(dir.c_str());
}

void AppendNumber(std::string* out, double v, bool as_float) {
  char buf[40];
  std::snprintf(buf, sizeof buf, as_float ? "%.9g" : "%.17g", v);
  out->append(buf);
}

// The t columns: seconds with 6 decimals (1 us, as candump -l timestamps), so
// 0.02 is "0.020000", not "0.019999999552965164" (the float period) or
// "0.020000000000000004" (ns * 1e-9).
void AppendSeconds(std::string* out, double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  out->append(buf);
}

std::string TrajectoryCsv(const RecordedRun& run, const std::vector<std::string>& names) {
  std::string s = "t";
  for (int j = 0; j < run.dof; ++j) s += "," + names[size_t(j)];
  s += "\n";
  for (int p = 0; p < run.points; ++p) {
    AppendSeconds(&s, (p + 1) * run.period);
    for (int j = 0; j < run.dof; ++j) {
      s += ",";
      AppendNumber(&s, run.trajectory[size_t(p) * size_t(run.dof) + size_t(j)], true);
    }
    s += "\n";
  }
  return s;
}

std::string StreamCsv(const RecordedRun& run, const std::vector<std::string>& names) {
  std::string s = "cycle,t";
  for (int j = 0; j < run.dof; ++j) s += ",target_" + names[size_t(j)];
  for (int j = 0; j < run.dof; ++j) s += ",actual_" + names[size_t(j)];
  s += "\n";
  const int cycles = run.stream_cycles();
  for (int c = 0; c < cycles; ++c) {
    s += std::to_string(c);
    s += ",";
    AppendSeconds(&s, size_t(c) < run.stream_time.size() ? run.stream_time[size_t(c)] : 0.0);
    for (const std::vector<double>* v : {&run.stream_target, &run.stream_actual})
      for (int j = 0; j < run.dof; ++j) {
        s += ",";
        AppendNumber(&s, (*v)[size_t(c) * size_t(run.dof) + size_t(j)], false);
      }
    s += "\n";
  }
  return s;
}

json RunToJson(const RecordedRun& r, uint64_t image_hash, uint64_t traj_hash,
               uint64_t stream_hash) {
  json j;
  j["id"] = r.id;
  j["started_utc"] = r.started_utc;
  j["source"] = r.source;
  j["image"] = {{"file", r.id + "/image.png"},
                {"width", r.image_width},
                {"height", r.image_height},
                {"channels", r.image_channels},
                {"fnv1a64", Hex64(image_hash)}};
  j["joint_state"] = {{"position", r.q}, {"velocity", r.dq}};
  j["model"] = {
      {"name", r.model_name}, {"content_hash", Hex64(r.model_hash)}, {"path", r.model_path}};
  j["trajectory"] = {{"file", r.id + "/trajectory.csv"},
                     {"points", r.points},
                     {"dof", r.dof},
                     {"period", r.period},
                     {"fnv1a64", Hex64(traj_hash)}};
  j["stream"] = {{"file", r.id + "/stream.csv"},
                 {"bus", r.bus},
                 {"cycles", r.stream_cycles()},
                 {"fnv1a64", Hex64(stream_hash)}};
  j["timing_ms"] = {{"infer", r.infer_ms}, {"stream", r.stream_ms}};
  j["verdict"] = {{"safety", r.safety_ok ? "ok" : "unsafe"},
                  {"violations", r.violations},
                  {"stream", r.stream_state},
                  {"fault", r.fault},
                  {"approved", r.approved}};
  return j;
}

RecordingError CheckRun(const RecordedRun& r, const RecordingHeader& h) {
  if (r.dof <= 0 || size_t(r.dof) != h.joint_names.size())
    return Err(Code::kBadField, "run " + r.id + ": dof " + std::to_string(r.dof) +
                                    " but the recording has " +
                                    std::to_string(h.joint_names.size()) + " joints");
  if (r.points <= 0 || r.trajectory.size() != size_t(r.points) * size_t(r.dof))
    return Err(Code::kBadField, "run " + r.id + ": trajectory has " +
                                    std::to_string(r.trajectory.size()) +
                                    " values, expected points*dof");
  if (r.q.size() != size_t(r.dof) || (!r.dq.empty() && r.dq.size() != size_t(r.dof)))
    return Err(Code::kBadField, "run " + r.id + ": joint state must have dof values");
  if (r.stream_target.size() != r.stream_actual.size() ||
      r.stream_target.size() % size_t(r.dof) != 0 ||
      r.stream_time.size() != size_t(r.stream_cycles()))
    return Err(Code::kBadField, "run " + r.id + ": stream log columns differ in length");
  return Ok();
}

// ---------------------------------------------------------------- reading

// The line of the first number literal in `text` that overflows a double
// ("1e400"), as a string; "1" if none is found.
std::string NumberOverflowLine(const std::string& text) {
  int line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] == '"') {  // skip strings: digits in them are not numbers
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      continue;
    }
    if ((text[i] == '-' || std::isdigit(static_cast<unsigned char>(text[i]))) &&
        (i == 0 || std::strchr(" \t\r\n:,[", text[i - 1]))) {
      const char* start = text.c_str() + i;
      char* end = nullptr;
      const double v = std::strtod(start, &end);
      if (end != start && !std::isfinite(v)) return std::to_string(line);
      i += size_t(end > start ? end - start - 1 : 0);
    }
  }
  return "1";
}

// Small typed accessors that name the JSON path in their errors.
struct Field {
  const std::string& file;
  RecordingError* err;

  const json* Get(const json& obj, const char* key, const std::string& path) {
    if (!err->ok()) return nullptr;
    if (!obj.is_object() || !obj.contains(key)) {
      *err = Err(Code::kMissingField, file + ": " + path + key + ": missing");
      return nullptr;
    }
    return &obj[key];
  }
  void Bad(const std::string& path, const char* key, const char* want) {
    if (err->ok()) *err = Err(Code::kBadField, file + ": " + path + key + ": " + want);
  }
  std::string Str(const json& obj, const char* key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (!v) return {};
    if (!v->is_string()) return Bad(path, key, "not a string"), std::string();
    return v->get<std::string>();
  }
  double Num(const json& obj, const char* key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (!v) return 0;
    if (!v->is_number()) return Bad(path, key, "not a number"), 0.0;
    return v->get<double>();
  }
  int Int(const json& obj, const char* key, const std::string& path, int min) {
    const json* v = Get(obj, key, path);
    if (!v) return 0;
    if (!v->is_number_integer() || v->get<int64_t>() < min || v->get<int64_t>() > (1 << 30))
      return Bad(path, key, ("not an integer >= " + std::to_string(min)).c_str()), 0;
    return v->get<int>();
  }
  bool Bool(const json& obj, const char* key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (!v) return false;
    if (!v->is_boolean()) return Bad(path, key, "not true/false"), false;
    return v->get<bool>();
  }
  std::vector<double> Numbers(const json& obj, const char* key, const std::string& path) {
    const json* v = Get(obj, key, path);
    std::vector<double> out;
    if (!v) return out;
    if (!v->is_array()) return Bad(path, key, "not an array of numbers"), out;
    for (const json& e : *v) {
      if (!e.is_number()) return Bad(path, key, "not an array of numbers"), std::vector<double>();
      out.push_back(e.get<double>());
    }
    return out;
  }
  std::vector<std::string> Strings(const json& obj, const char* key, const std::string& path) {
    const json* v = Get(obj, key, path);
    std::vector<std::string> out;
    if (!v) return out;
    if (!v->is_array()) return Bad(path, key, "not an array of strings"), out;
    for (const json& e : *v) {
      if (!e.is_string())
        return Bad(path, key, "not an array of strings"), std::vector<std::string>();
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  uint64_t Hash(const json& obj, const char* key, const std::string& path) {
    const std::string s = Str(obj, key, path);
    uint64_t h = 0;
    if (err->ok() && !ParseHex64(s, &h)) Bad(path, key, "not a 64-bit hex hash");
    return h;
  }
};

// Parses a CSV with the exact header `expected` into rows of doubles.
RecordingError ReadCsv(const std::string& path, const std::string& display,
                       const std::vector<std::string>& expected, int expected_rows,
                       std::vector<double>* values, uint64_t* hash) {
  std::string text;
  RecordingError e = ReadAll(path, &text);
  if (!e.ok()) {
    if (e.code == Code::kMissingFile) e.message = display + ": missing (listed in recording.json)";
    return e;
  }
  *hash = RecordingFileHash(text.data(), text.size());
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::string want_header;
  for (size_t i = 0; i < expected.size(); ++i) want_header += (i ? "," : "") + expected[i];
  if (!std::getline(in, line))
    return Err(Code::kBadCsvHeader,
               display + ":1: empty file, expected header '" + want_header + "'");
  ++line_no;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != want_header)
    return Err(Code::kBadCsvHeader,
               display + ":1: header '" + line + "', expected '" + want_header + "'");
  const size_t cols = expected.size();
  int rows = 0;
  values->clear();
  // A row is at least one character and a separator per column: never
  // reserve more than the file can hold, whatever recording.json claims.
  const size_t rows_fit = text.size() / (2 * cols) + 1;
  values->reserve(std::min(size_t(expected_rows > 0 ? expected_rows : 0), rows_fit) * cols);
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    size_t start = 0, col = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      const std::string cell =
          line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (col < cols) {
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0' || !std::isfinite(v))
          return Err(Code::kBadNumber, display + ":" + std::to_string(line_no) + ": column " +
                                           std::to_string(col + 1) + " '" + expected[col] + "': '" +
                                           cell + "' is not a finite number");
        values->push_back(v);
      }
      ++col;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (col != cols)
      return Err(Code::kWrongColumnCount, display + ":" + std::to_string(line_no) + ": " +
                                              std::to_string(col) + " columns, expected " +
                                              std::to_string(cols) + " (" + want_header + ")");
    ++rows;
  }
  if (rows != expected_rows)
    return Err(Code::kRowCountMismatch, display + ": " + std::to_string(rows) +
                                            " data rows, recording.json says " +
                                            std::to_string(expected_rows));
  return Ok();
}

RecordingError HashMismatch(const std::string& display, uint64_t want, uint64_t got) {
  return Err(Code::kHashMismatch, display + ": content changed since it was recorded (fnv1a64 " +
                                      Hex64(got) + ", recording.json says " + Hex64(want) + ")");
}

RecordingError ReadRun(const std::string& dir, const std::string& file, const json& j, int index,
                       const RecordingHeader& header, RecordedRun* r) {
  RecordingError err;
  Field f{file, &err};
  const std::string p = "runs[" + std::to_string(index) + "].";
  r->id = f.Str(j, "id", p);
  r->started_utc = f.Str(j, "started_utc", p);
  r->source = f.Str(j, "source", p);
  const json* image = f.Get(j, "image", p);
  const json* state = f.Get(j, "joint_state", p);
  const json* model = f.Get(j, "model", p);
  const json* traj = f.Get(j, "trajectory", p);
  const json* stream = f.Get(j, "stream", p);
  const json* timing = f.Get(j, "timing_ms", p);
  const json* verdict = f.Get(j, "verdict", p);
  if (!err.ok()) return err;
  const std::string image_file = f.Str(*image, "file", p + "image.");
  r->image_width = f.Int(*image, "width", p + "image.", 1);
  r->image_height = f.Int(*image, "height", p + "image.", 1);
  r->image_channels = f.Int(*image, "channels", p + "image.", 1);
  const uint64_t image_hash = f.Hash(*image, "fnv1a64", p + "image.");
  r->q = f.Numbers(*state, "position", p + "joint_state.");
  r->dq = f.Numbers(*state, "velocity", p + "joint_state.");
  r->model_name = f.Str(*model, "name", p + "model.");
  r->model_hash = f.Hash(*model, "content_hash", p + "model.");
  r->model_path = f.Str(*model, "path", p + "model.");
  const std::string traj_file = f.Str(*traj, "file", p + "trajectory.");
  r->points = f.Int(*traj, "points", p + "trajectory.", 1);
  r->dof = f.Int(*traj, "dof", p + "trajectory.", 1);
  r->period = f.Num(*traj, "period", p + "trajectory.");
  const uint64_t traj_hash = f.Hash(*traj, "fnv1a64", p + "trajectory.");
  const std::string stream_file = f.Str(*stream, "file", p + "stream.");
  r->bus = f.Str(*stream, "bus", p + "stream.");
  const int cycles = f.Int(*stream, "cycles", p + "stream.", 0);
  const uint64_t stream_hash = f.Hash(*stream, "fnv1a64", p + "stream.");
  r->infer_ms = f.Num(*timing, "infer", p + "timing_ms.");
  r->stream_ms = f.Num(*timing, "stream", p + "timing_ms.");
  const std::string safety = f.Str(*verdict, "safety", p + "verdict.");
  r->violations = f.Strings(*verdict, "violations", p + "verdict.");
  r->stream_state = f.Str(*verdict, "stream", p + "verdict.");
  r->fault = f.Str(*verdict, "fault", p + "verdict.");
  r->approved = f.Bool(*verdict, "approved", p + "verdict.");
  if (!err.ok()) return err;
  if (safety != "ok" && safety != "unsafe")
    f.Bad(p + "verdict.", "safety", "must be \"ok\" or \"unsafe\"");
  r->safety_ok = safety == "ok";
  if (!(r->period > 0)) f.Bad(p + "trajectory.", "period", "must be > 0");
  // Ceilings before any file is read: the counts size the CSV buffers.
  if (const std::string bad = io::OutOfRange(r->points, 1, kMaxRecordedPoints); !bad.empty())
    f.Bad(p + "trajectory.", "points", bad.c_str());
  if (const std::string bad = io::OutOfRange(cycles, 0, kMaxRecordedCycles); !bad.empty())
    f.Bad(p + "stream.", "cycles", bad.c_str());
  if (size_t(r->dof) != header.joint_names.size())
    f.Bad(p + "trajectory.", "dof",
          ("must equal the robot's " + std::to_string(header.joint_names.size()) + " joints")
              .c_str());
  if (r->q.size() != size_t(r->dof)) f.Bad(p + "joint_state.", "position", "must have dof values");
  if (!r->dq.empty() && r->dq.size() != size_t(r->dof))
    f.Bad(p + "joint_state.", "velocity", "must be empty or have dof values");
  if (r->id.empty() || r->id.find('/') != std::string::npos || r->id[0] == '.')
    f.Bad(p, "id", "must be a plain folder name");
  if (!err.ok()) return err;

  // Files: paths are relative to the recording folder and stay inside it,
  // also after symlinks (a run's image.png linked to ../scene.png is refused).
  const std::pair<const char*, const std::string*> files[] = {
      {"image", &image_file}, {"trajectory", &traj_file}, {"stream", &stream_file}};
  for (const auto& [field, rel] : files)
    if (rel->empty() || (*rel)[0] == '/' || rel->find("..") != std::string::npos ||
        !ResolvesInside(dir, *rel))
      return Err(Code::kBadField, file + ": " + p + field + ".file: '" + *rel +
                                      "' must be a path inside the recording folder");

  std::string image_bytes;
  RecordingError e = ReadAll(dir + "/" + image_file, &image_bytes);
  if (!e.ok()) {
    if (e.code == Code::kMissingFile)
      e.message = dir + "/" + image_file + ": missing (listed in recording.json)";
    return e;
  }
  const uint64_t got_image = RecordingFileHash(image_bytes.data(), image_bytes.size());
  if (got_image != image_hash) return HashMismatch(dir + "/" + image_file, image_hash, got_image);

  std::vector<std::string> cols = {"t"};
  for (const std::string& n : header.joint_names) cols.push_back(n);
  std::vector<double> values;
  uint64_t got = 0;
  e = ReadCsv(dir + "/" + traj_file, dir + "/" + traj_file, cols, r->points, &values, &got);
  if (!e.ok()) return e;
  if (got != traj_hash) return HashMismatch(dir + "/" + traj_file, traj_hash, got);
  r->trajectory.resize(size_t(r->points) * size_t(r->dof));
  for (int i = 0; i < r->points; ++i)
    for (int d = 0; d < r->dof; ++d)
      r->trajectory[size_t(i) * size_t(r->dof) + size_t(d)] =
          float(values[size_t(i) * cols.size() + 1 + size_t(d)]);

  cols = {"cycle", "t"};
  for (const std::string& n : header.joint_names) cols.push_back("target_" + n);
  for (const std::string& n : header.joint_names) cols.push_back("actual_" + n);
  e = ReadCsv(dir + "/" + stream_file, dir + "/" + stream_file, cols, cycles, &values, &got);
  if (!e.ok()) return e;
  if (got != stream_hash) return HashMismatch(dir + "/" + stream_file, stream_hash, got);
  r->stream_time.resize(size_t(cycles));
  r->stream_target.resize(size_t(cycles) * size_t(r->dof));
  r->stream_actual.resize(size_t(cycles) * size_t(r->dof));
  for (int c = 0; c < cycles; ++c) {
    const double* row = &values[size_t(c) * cols.size()];
    r->stream_time[size_t(c)] = row[1];
    for (int d = 0; d < r->dof; ++d) {
      r->stream_target[size_t(c) * size_t(r->dof) + size_t(d)] = row[2 + d];
      r->stream_actual[size_t(c) * size_t(r->dof) + size_t(d)] = row[2 + r->dof + d];
    }
  }
  return Ok();
}

std::string RecordingJson(const Recording& rec, const std::vector<json>& runs) {
  json j;
  j["format"] = "hndp-recording";
  j["schema_version"] = kRecordingSchemaVersion;
  j["created_utc"] = rec.created_utc;
  j["hndp_version"] = rec.header.hndp_version;
  j["host"] = rec.header.host;
  j["robot"] = {{"name", rec.header.robot_name}, {"joints", rec.header.joint_names}};
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

// Writes the run's three files into `run_dir` (which must exist).
RecordingError WriteRunFiles(const std::string& run_dir, const RecordingHeader& h,
                             const RecordedRun& r, const std::vector<uint8_t>& png, json* entry) {
  const std::string image(png.begin(), png.end());
  const std::string traj = TrajectoryCsv(r, h.joint_names);
  const std::string stream = StreamCsv(r, h.joint_names);
  RecordingError e = WriteAtomic(run_dir + "/image.png", image);
  if (e.ok()) e = WriteAtomic(run_dir + "/trajectory.csv", traj);
  if (e.ok()) e = WriteAtomic(run_dir + "/stream.csv", stream);
  if (!e.ok()) return e;
  *entry = RunToJson(r, RecordingFileHash(image.data(), image.size()),
                     RecordingFileHash(traj.data(), traj.size()),
                     RecordingFileHash(stream.data(), stream.size()));
  return Ok();
}

std::string TempName(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(std::time(nullptr));
}

std::string ParentDir(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

RecordingError ReadRecordingImpl(const std::string& dir, Recording* out);

const char* RecordingErrorName(RecordingErrorCode code) noexcept {
  switch (code) {
    case Code::kOk:
      return "ok";
    case Code::kIoError:
      return "io_error";
    case Code::kMissingFile:
      return "missing_file";
    case Code::kBadJson:
      return "bad_json";
    case Code::kMissingField:
      return "missing_field";
    case Code::kBadField:
      return "bad_field";
    case Code::kFutureVersion:
      return "future_version";
    case Code::kBadCsvHeader:
      return "bad_csv_header";
    case Code::kWrongColumnCount:
      return "wrong_column_count";
    case Code::kBadNumber:
      return "bad_number";
    case Code::kRowCountMismatch:
      return "row_count_mismatch";
    case Code::kHashMismatch:
      return "hash_mismatch";
  }
  return "unknown";
}

uint64_t RecordingFileHash(const void* data, size_t size) noexcept { return Fnv1a64(data, size); }

std::string Recording::ImagePath(const RecordedRun& run) const {
  return dir + "/" + run.id + "/image.png";
}

RecordingError ReadRecordingImpl(const std::string& dir, Recording* out) {
  *out = Recording();
  out->dir = dir;
  const std::string file = dir + "/recording.json";
  if (!IsDir(dir)) return Err(Code::kMissingFile, dir + ": no such recording folder");
  std::string text;
  RecordingError e = ReadAll(file, &text);
  if (!e.ok()) return e;
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    // Re-parse with exceptions off is not enough to get a position: ask once more for the message.
    std::string why = "not valid JSON";
    try {
      const json again = json::parse(text);
      (void)again;
    } catch (const json::parse_error& pe) {
      why = pe.what();
      const size_t at = why.find("parse error");
      if (at != std::string::npos) why = why.substr(at);
    } catch (const json::out_of_range&) {
      // A number past double's range (1e400) is nlohmann's 406, not a parse_error.
      return Err(Code::kBadJson,
                 file + ":" + NumberOverflowLine(text) + ": a number past the range of a double");
    }
    return Err(Code::kBadJson, file + ": " + why);
  }
  if (!j.is_object()) return Err(Code::kBadJson, file + ": top level is not a JSON object");
  RecordingError err;
  Field f{file, &err};
  const std::string format = f.Str(j, "format", "");
  if (err.ok() && format != "hndp-recording")
    return Err(Code::kBadField, file + ": format: '" + format + "', expected 'hndp-recording'");
  out->schema_version = f.Int(j, "schema_version", "", 1);
  if (!err.ok()) return err;
  if (out->schema_version > kRecordingSchemaVersion)
    return Err(Code::kFutureVersion,
               file + ": schema_version " + std::to_string(out->schema_version) +
                   " is newer than this hndp reads (" + std::to_string(kRecordingSchemaVersion) +
                   "): upgrade hndp");
  out->created_utc = f.Str(j, "created_utc", "");
  out->header.hndp_version = f.Str(j, "hndp_version", "");
  out->header.host = f.Str(j, "host", "");
  const json* robot = f.Get(j, "robot", "");
  if (!err.ok()) return err;
  out->header.robot_name = f.Str(*robot, "name", "robot.");
  out->header.joint_names = f.Strings(*robot, "joints", "robot.");
  const json* runs = f.Get(j, "runs", "");
  if (!err.ok()) return err;
  if (out->header.joint_names.empty() || out->header.joint_names.size() > 16)
    return Err(Code::kBadField, file + ": robot.joints: expected 1..16 joint names");
  if (!runs->is_array()) return Err(Code::kBadField, file + ": runs: not an array");
  int index = 0;
  for (const json& rj : *runs) {
    RecordedRun run;
    if (!rj.is_object())
      return Err(Code::kBadField, file + ": runs[" + std::to_string(index) + "]: not an object");
    e = ReadRun(dir, file, rj, index, out->header, &run);
    if (!e.ok()) return e;
    for (const RecordedRun& other : out->runs)
      if (other.id == run.id)
        return Err(Code::kBadField,
                   file + ": runs[" + std::to_string(index) + "].id: '" + run.id + "' repeated");
    out->runs.push_back(std::move(run));
    ++index;
  }
  return Ok();
}

RecordingError AppendRunImpl(const std::string& dir_in, const RecordingHeader& header_in,
                             const RecordedRun& run_in, const std::vector<uint8_t>& image_png,
                             std::string* assigned_id) {
  std::string dir = dir_in;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  RecordingHeader header = header_in;
  if (header.hndp_version.empty()) header.hndp_version = HNDP_VERSION_STRING;
  RecordedRun run = run_in;
  if (image_png.empty()) return Err(Code::kBadField, "run: no image bytes");

  if (!Exists(dir)) {
    // New recording: build it completely in a temp folder, then one rename.
    if (run.id.empty()) run.id = "run-0001";
    RecordingError e = CheckRun(run, header);
    if (!e.ok()) return e;
    const std::string tmp = TempName(dir);
    if (::mkdir(tmp.c_str(), 0755) != 0)
      return Err(Code::kIoError, tmp + ": cannot create: " + std::strerror(errno));
    const std::string run_dir = tmp + "/" + run.id;
    json entry;
    if (::mkdir(run_dir.c_str(), 0755) != 0)
      e = Err(Code::kIoError, run_dir + ": cannot create: " + std::strerror(errno));
    if (e.ok()) e = WriteRunFiles(run_dir, header, run, image_png, &entry);
    Recording rec;
    rec.created_utc = run.started_utc.empty() ? io::UtcNowMilliseconds() : run.started_utc;
    rec.header = header;
    if (e.ok()) e = WriteAtomic(tmp + "/recording.json", RecordingJson(rec, {entry}));
    if (e.ok()) {
      if (::rename(tmp.c_str(), dir.c_str()) != 0)
        e = Err(Code::kIoError,
                dir + ": cannot rename the new recording into place: " + std::strerror(errno));
    }
    if (!e.ok()) {
      RemoveTree(tmp);
      return e;
    }
    io::SyncFolder(ParentDir(dir));
    if (assigned_id) *assigned_id = run.id;
    return Ok();
  }

  // Existing recording: it must read cleanly (never append to a corrupted one).
  Recording rec;
  RecordingError e = ReadRecordingImpl(dir, &rec);
  if (!e.ok()) return e;
  if (rec.header.joint_names != header.joint_names)
    return Err(Code::kBadField,
               dir + "/recording.json: robot.joints differ from this run's joints");
  if (run.id.empty()) {
    for (int n = 1;; ++n) {
      char id[32];
      std::snprintf(id, sizeof id, "run-%04d", n);
      bool used = Exists(dir + "/" + id);
      for (const RecordedRun& r : rec.runs) used = used || r.id == id;
      if (!used) {
        run.id = id;
        break;
      }
    }
  }
  for (const RecordedRun& r : rec.runs)
    if (r.id == run.id)
      return Err(Code::kBadField, dir + ": run id '" + run.id + "' already recorded");
  e = CheckRun(run, header);
  if (!e.ok()) return e;
  const std::string run_dir = dir + "/" + run.id;
  const std::string tmp = TempName(dir + "/." + run.id);
  if (::mkdir(tmp.c_str(), 0755) != 0)
    return Err(Code::kIoError, tmp + ": cannot create: " + std::strerror(errno));
  json entry;
  e = WriteRunFiles(tmp, header, run, image_png, &entry);
  if (e.ok() && ::rename(tmp.c_str(), run_dir.c_str()) != 0)
    e = Err(Code::kIoError, run_dir + ": cannot rename into place: " + std::strerror(errno));
  if (!e.ok()) {
    RemoveTree(tmp);
    return e;
  }
  // The index goes last: until it is replaced, the new run folder is ignored.
  std::string text;
  ReadAll(dir + "/recording.json", &text);
  json old = json::parse(text, nullptr, false);
  std::vector<json> runs(old["runs"].begin(), old["runs"].end());
  runs.push_back(entry);
  rec.header.hndp_version = header.hndp_version;
  e = WriteAtomic(dir + "/recording.json", RecordingJson(rec, runs));
  if (!e.ok()) return e;
  if (assigned_id) *assigned_id = run.id;
  return Ok();
}

// nlohmann/json throws on some inputs (e.g. invalid UTF-8 in a string being
// dumped); the public functions promise not to.
RecordingError ReadRecording(const std::string& dir, Recording* out) {
  try {
    return ReadRecordingImpl(dir, out);
  } catch (const std::exception& ex) {
    return Err(Code::kBadJson, dir + "/recording.json: " + ex.what());
  }
}

RecordingError AppendRun(const std::string& dir, const RecordingHeader& header,
                         const RecordedRun& run, const std::vector<uint8_t>& image_png,
                         std::string* assigned_id) {
  try {
    return AppendRunImpl(dir, header, run, image_png, assigned_id);
  } catch (const std::exception& ex) {
    return Err(Code::kBadField, dir + ": cannot write the recording: " + ex.what());
  }
}

}  // namespace hndp
