// The dataset loader and the shared file helpers.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "hndp/io/error.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/input_range.h"
#include "hndp/trainer/json_file.h"
#include "hndp/trainer/path_inside.h"

namespace hndp::trainer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& where, const std::string& what) {
  throw DatasetError(file + ": " + where + ": " + what);
}

const json& Field(const json& j, const char* key, const std::string& file,
                  const std::string& where) {
  if (!j.is_object()) Fail(file, where, "expected an object");
  auto it = j.find(key);
  if (it == j.end()) Fail(file, where + "." + key, "missing");
  return *it;
}

double Number(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = Field(j, key, file, where);
  if (!v.is_number()) Fail(file, where + "." + key, "expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(file, where + "." + key, "not finite");
  return d;
}

int Integer(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = Field(j, key, file, where);
  if (!v.is_number_integer()) Fail(file, where + "." + key, "expected an integer, got " + v.dump());
  const double d = v.is_number_unsigned() ? double(v.get<uint64_t>()) : double(v.get<int64_t>());
  if (const std::string bad = OutOfRange(d, -1e9, 1e9); !bad.empty())
    Fail(file, where + "." + key, bad);
  return v.get<int>();
}

// A `label` is the digit the image shows: the trunk's pretraining classes.
int Digit(const json& j, const std::string& file, const std::string& where) {
  const int label = Integer(j, "label", file, where);
  if (label < 0 || label > 9)
    Fail(file, where + ".label", "expected a digit 0..9, got " + std::to_string(label));
  return label;
}

std::string String(const json& j, const char* key, const std::string& file,
                   const std::string& where) {
  const json& v = Field(j, key, file, where);
  if (!v.is_string()) Fail(file, where + "." + key, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

std::vector<double> Numbers(const json& v, size_t n, const std::string& file,
                            const std::string& where) {
  if (!v.is_array() || (n > 0 && v.size() != n)) {
    Fail(file, where,
         "expected " + std::to_string(n) + " numbers, got " +
             (v.is_array() ? std::to_string(v.size()) : v.dump()));
  }
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    // JSON has no NaN: nlohmann writes it as null.
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      Fail(file, where + "[" + std::to_string(i) + "]",
           "expected a finite number, got " + v[i].dump());
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

ObjectPose PoseField(const json& v, const std::string& file, const std::string& where) {
  ObjectPose p;
  p.x = Number(v, "x", file, where);
  p.y = Number(v, "y", file, where);
  p.z = Number(v, "z", file, where);
  p.yaw = Number(v, "yaw", file, where);
  return p;
}

json PoseToJson(const Pose& p) {
  return {{"rotation", std::vector<double>(p.rotation, p.rotation + 9)},
          {"position", std::vector<double>(p.position, p.position + 3)}};
}

Pose PoseFromJson(const json& j, const std::string& file, const std::string& where) {
  Pose p;
  const auto r = Numbers(Field(j, "rotation", file, where), 9, file, where + ".rotation");
  const auto t = Numbers(Field(j, "position", file, where), 3, file, where + ".position");
  std::copy(r.begin(), r.end(), p.rotation);
  std::copy(t.begin(), t.end(), p.position);
  return p;
}

// "j1".. (built with += : GCC 12 warns falsely on "literal" + std::string).
std::string JointName(int i) {
  std::string s = "j";
  s += std::to_string(i + 1);
  return s;
}

}  // namespace

json RobotToJson(const RobotModel& r, const std::string& name) {
  json links = json::array(), limits = json::array(), names = json::array();
  for (int i = 0; i < r.dof; ++i) {
    const DhLink& l = r.links[i];
    links.push_back({{"a", l.a}, {"d", l.d}, {"alpha", l.alpha}, {"theta_offset", l.theta_offset}});
    const JointLimits& m = r.limits[i];
    limits.push_back({{"q_min", m.q_min},
                      {"q_max", m.q_max},
                      {"v_max", m.v_max},
                      {"a_max", m.a_max},
                      {"j_max", m.j_max}});
    names.push_back(JointName(i));
  }
  return {{"name", name},
          {"dof", r.dof},
          {"joint_names", names},
          {"kinematics", "modified_dh"},
          {"links", links},
          {"flange", PoseToJson(r.flange)},
          {"tool", PoseToJson(r.tool)},
          {"limits", limits}};
}

RobotModel RobotFromJson(const json& j, const std::string& file) {
  const std::string w = "robot";
  RobotModel r;
  r.dof = Integer(j, "dof", file, w);
  if (r.dof < 1 || r.dof > kMaxJoints) {
    Fail(file, w + ".dof", "must be 1.." + std::to_string(kMaxJoints));
  }
  const json& links = Field(j, "links", file, w);
  const json& limits = Field(j, "limits", file, w);
  if (!links.is_array() || links.size() != static_cast<size_t>(r.dof)) {
    Fail(file, w + ".links", "expected " + std::to_string(r.dof) + " links");
  }
  if (!limits.is_array() || limits.size() != static_cast<size_t>(r.dof)) {
    Fail(file, w + ".limits", "expected " + std::to_string(r.dof) + " entries");
  }
  for (int i = 0; i < r.dof; ++i) {
    const std::string li = w + ".links[" + std::to_string(i) + "]";
    r.links[i] = {Number(links[i], "a", file, li), Number(links[i], "d", file, li),
                  Number(links[i], "alpha", file, li), Number(links[i], "theta_offset", file, li)};
    const std::string mi = w + ".limits[" + std::to_string(i) + "]";
    JointLimits& m = r.limits[i];
    m.q_min = Number(limits[i], "q_min", file, mi);
    m.q_max = Number(limits[i], "q_max", file, mi);
    m.v_max = Number(limits[i], "v_max", file, mi);
    m.a_max = Number(limits[i], "a_max", file, mi);
    m.j_max = Number(limits[i], "j_max", file, mi);
    if (!(m.q_min < m.q_max) || !(m.v_max > 0) || !(m.a_max > 0) || !(m.j_max > 0)) {
      Fail(file, mi, "needs q_min < q_max and positive v/a/j limits");
    }
  }
  r.flange = PoseFromJson(Field(j, "flange", file, w), file, w + ".flange");
  r.tool = PoseFromJson(Field(j, "tool", file, w), file, w + ".tool");
  return r;
}

std::string Dataset::Path(const std::string& relative) const {
  return (fs::path(dir) / relative).string();
}

cv::Mat Dataset::LoadImage(const DatasetObservation& o) const {
  const std::string path = Path(o.image);
  cv::Mat bgr;
  try {
    bgr = ReadImageFile(path, image.channels == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const ImageFileError& e) {
    throw DatasetError(e.what());
  }
  if (bgr.cols != image.width || bgr.rows != image.height) {
    throw DatasetError(path + ": image is " + std::to_string(bgr.cols) + "x" +
                       std::to_string(bgr.rows) + ", dataset.json says " +
                       std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  if (image.channels == 1) return bgr;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

Dataset LoadDataset(const std::string& dir) {
  Dataset d;
  d.dir = dir;
  const std::string file = (fs::path(dir) / "dataset.json").string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw DatasetError(dir + ": not a folder (a dataset is a folder)");
  if (!fs::exists(file, ec)) throw DatasetError(file + ": cannot open (not a dataset folder?)");
  json j;
  try {
    j = ReadJsonFile(file);
  } catch (const JsonFileError& e) {
    throw DatasetError(e.what());
  }
  if (!j.is_object()) throw DatasetError(file + ": expected a JSON object at the top");
  if (j.contains("format") && j["format"] != "hndp-dataset")
    Fail(file, "format", "expected \"hndp-dataset\", got " + j["format"].dump());
  d.schema_version = Integer(j, "schema_version", file, "dataset");
  if (d.schema_version != kDatasetSchemaVersion) {
    Fail(file, "schema_version",
         std::to_string(d.schema_version) + " is not supported (this build reads " +
             std::to_string(kDatasetSchemaVersion) + ")");
  }
  const json& robot = Field(j, "robot", file, "dataset");
  d.robot = RobotFromJson(robot, file);
  d.robot_name = String(robot, "name", file, "robot");
  if (d.robot_name.empty()) Fail(file, "robot.name", "must not be empty");
  const json& names = Field(robot, "joint_names", file, "robot");
  if (!names.is_array() || names.size() != static_cast<size_t>(d.robot.dof)) {
    Fail(file, "robot.joint_names", "expected " + std::to_string(d.robot.dof) + " names");
  }
  for (const auto& n : names) d.joint_names.push_back(n.is_string() ? n.get<std::string>() : "?");
  d.control_period = Number(j, "control_period_s", file, "dataset");
  if (!(d.control_period > 0)) Fail(file, "control_period_s", "must be > 0");
  d.trajectory_points = Integer(j, "trajectory_points", file, "dataset");
  if (const std::string bad = OutOfRange(d.trajectory_points, 2, kMaxTrajectoryPoints);
      !bad.empty())
    Fail(file, "trajectory_points", bad);
  d.task = Field(j, "task", file, "dataset");
  d.task_name = String(d.task, "name", file, "task");
  d.split = String(d.task, "split", file, "task");
  const json& img = Field(d.task, "image", file, "task");
  d.image = {Integer(img, "width", file, "task.image"), Integer(img, "height", file, "task.image"),
             Integer(img, "channels", file, "task.image")};
  for (const auto& [key, v] :
       {std::pair<const char*, int>{"width", d.image.width}, {"height", d.image.height}})
    if (const std::string bad = OutOfRange(v, 1, kMaxImageFileSide); !bad.empty())
      Fail(file, std::string("task.image.") + key, bad);
  if (d.image.channels != 1 && d.image.channels != 3)
    Fail(file, "task.image.channels", "must be 1 or 3, got " + std::to_string(d.image.channels));
  const json& regions = Field(j, "regions", file, "dataset");
  if (!regions.is_array() || regions.empty()) Fail(file, "regions", "expected a non-empty array");
  if (regions.size() > size_t(kMaxDatasetRegions))
    Fail(file, "regions", OutOfRange(double(regions.size()), 1, kMaxDatasetRegions));
  std::set<int> ids;
  std::set<std::string> region_names;
  for (size_t i = 0; i < regions.size(); ++i) {
    const std::string w = "regions[" + std::to_string(i) + "]";
    const json& rj = regions[i];
    DatasetRegion r;
    r.id = Integer(rj, "id", file, w);
    if (const std::string bad = OutOfRange(r.id, 0, kMaxDatasetRegions - 1); !bad.empty())
      Fail(file, w + ".id", bad);
    if (!ids.insert(r.id).second)
      Fail(file, w + ".id", std::to_string(r.id) + " is already used by another region");
    r.name = String(rj, "name", file, w);
    if (r.name.empty()) Fail(file, w + ".name", "must not be empty");
    if (!region_names.insert(r.name).second)
      Fail(file, w + ".name", "'" + r.name + "' is already used by another region");
    r.label = rj.contains("label") ? Digit(rj, file, w) : -1;
    if (rj.contains("object") && !rj["object"].is_null()) {
      r.has_object = true;
      r.object = PoseField(rj["object"], file, w + ".object");
    }
    r.demo_file = String(rj, "demo", file, w);
    if (ResolveInsideFolder(dir, r.demo_file).empty())
      Fail(file, w + ".demo", "'" + r.demo_file + "' must be a path inside the dataset folder");
    try {
      r.demo = ReadDemoCsv(d.Path(r.demo_file));
    } catch (const FileFormatError& e) {
      throw DatasetError(file + ": " + w + ".demo: " + e.what());
    }
    if (r.demo.dof() != d.robot.dof) {
      Fail(file, w + ".demo",
           r.demo_file + " has " + std::to_string(r.demo.dof()) + " joint columns, robot has " +
               std::to_string(d.robot.dof));
    }
    for (int k = 0; k < r.demo.rows(); ++k)
      for (int q = 0; q < d.robot.dof; ++q) {
        const double v = r.demo.q[size_t(k) * size_t(d.robot.dof) + size_t(q)];
        const JointLimits& m = d.robot.limits[q];
        if (v < m.q_min || v > m.q_max)
          Fail(file, w + ".demo",
               r.demo_file + ":" + std::to_string(k + 2) + ": " + d.joint_names[size_t(q)] + " = " +
                   ShortNumber(v) + " rad is outside the robot's limits [" + ShortNumber(m.q_min) +
                   ", " + ShortNumber(m.q_max) + "]");
      }
    const json& obs = Field(rj, "observations", file, w);
    if (!obs.is_array() || obs.empty())
      Fail(file, w + ".observations", "expected a non-empty array");
    if (obs.size() > size_t(kMaxObservationsPerRegion))
      Fail(file, w + ".observations",
           OutOfRange(double(obs.size()), 1, kMaxObservationsPerRegion) + " observations");
    for (size_t k = 0; k < obs.size(); ++k) {
      const std::string wo = w + ".observations[" + std::to_string(k) + "]";
      DatasetObservation o;
      o.image = String(obs[k], "image", file, wo);
      if (ResolveInsideFolder(dir, o.image).empty())
        Fail(file, wo + ".image", "'" + o.image + "' must be a path inside the dataset folder");
      const std::string image_path = d.Path(o.image);
      if (!fs::exists(image_path)) Fail(file, wo + ".image", "file '" + o.image + "' not found");
      try {
        const ImageFileHeader h = CheckImageFile(image_path);
        if (h.width != d.image.width || h.height != d.image.height ||
            h.channels != d.image.channels)
          Fail(file, wo + ".image",
               o.image + " is " + std::to_string(h.width) + "x" + std::to_string(h.height) + "x" +
                   std::to_string(h.channels) + ", task.image says " +
                   std::to_string(d.image.width) + "x" + std::to_string(d.image.height) + "x" +
                   std::to_string(d.image.channels));
      } catch (const ImageFileError& e) {
        Fail(file, wo + ".image", e.what());
      }
      o.joint_state =
          Numbers(Field(obs[k], "joint_state", file, wo), d.robot.dof, file, wo + ".joint_state");
      for (int q = 0; q < d.robot.dof; ++q) {
        const JointLimits& m = d.robot.limits[q];
        if (const std::string bad = OutOfRange(o.joint_state[size_t(q)], m.q_min, m.q_max);
            !bad.empty())
          Fail(file, wo + ".joint_state[" + std::to_string(q) + "]",
               "outside the robot's limits: " + bad);
      }
      if (obs[k].contains("object") && !obs[k]["object"].is_null()) {
        o.has_object = true;
        o.object = PoseField(obs[k]["object"], file, wo + ".object");
      }
      o.label = obs[k].contains("label") ? Digit(obs[k], file, wo) : -1;
      o.round = obs[k].contains("round") ? Integer(obs[k], "round", file, wo) : 0;
      if (o.round < 0) Fail(file, wo + ".round", "must be >= 0, got " + std::to_string(o.round));
      if (obs[k].contains("seed")) {
        const json& s = obs[k]["seed"];
        if (!s.is_number_unsigned() && !s.is_number_integer()) {
          Fail(file, wo + ".seed", "expected an integer");
        }
        o.seed = s.get<uint64_t>();
      }
      if (obs[k].contains("extra")) o.extra = obs[k]["extra"];
      r.observations.push_back(std::move(o));
    }
    d.regions.push_back(std::move(r));
  }
  return d;
}

void WriteTrajectoryCsv(const std::string& path, const Scene& scene, const JointTrajectory& traj) {
  std::vector<std::string> names;
  for (int j = 0; j < traj.dof; ++j) names.push_back(JointName(j));
  std::vector<double> t{0.0}, q(scene.start_q.begin(), scene.start_q.begin() + traj.dof);
  for (int k = 0; k < traj.points(); ++k) {
    t.push_back((k + 1) * traj.period);
    q.insert(q.end(), traj.point(k), traj.point(k) + traj.dof);
  }
  WriteDemoCsv(path, names, t, q);
}

JointTrajectory TrajectoryFromDemo(const Demo& demo) {
  JointTrajectory traj;
  traj.dof = demo.dof();
  const int first = demo.t.front() == 0.0 ? 1 : 0;
  if (demo.rows() - first >= 2) traj.period = demo.t[first + 1] - demo.t[first];
  traj.q.assign(demo.q.begin() + static_cast<ptrdiff_t>(first) * demo.dof(), demo.q.end());
  return traj;
}

JointTrajectory ReadTrajectoryCsv(const std::string& path, const Scene& scene) {
  const Demo demo = ReadDemoCsv(path);
  const int first = demo.t.front() == 0.0 ? 1 : 0;
  if (demo.rows() - first != kDemoPoints) {
    throw FileFormatError(path + ": expected " + std::to_string(kDemoPoints) +
                          " points after t=0 at " + std::to_string(kControlPeriod) + " s, got " +
                          std::to_string(demo.rows() - first));
  }
  for (int k = first; k < demo.rows(); ++k) {
    const double expected = (k - first + 1) * kControlPeriod;
    if (std::abs(demo.t[k] - expected) > 1e-6) {
      throw FileFormatError(path + ":" + std::to_string(k + 2) +
                            ": t = " + std::to_string(demo.t[k]) + ", expected " +
                            std::to_string(expected) + " (50 Hz)");
    }
  }
  (void)scene;
  return TrajectoryFromDemo(demo);
}

void WriteImageAtomically(const std::string& path, const cv::Mat& image) {
  cv::Mat out = image;
  if (image.channels() == 3) cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  const std::string ext = fs::path(path).extension().string();
  std::vector<uchar> bytes;
  const std::vector<int> params =
      (ext == ".png") ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 6} : std::vector<int>{};
  if (!cv::imencode(ext.empty() ? ".png" : ext, out, bytes, params)) {
    throw hndp::Error(path + ": cannot encode image");
  }
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace hndp::trainer
