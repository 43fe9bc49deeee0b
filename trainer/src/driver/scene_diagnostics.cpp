#include "hndp/trainer/driver/scene_diagnostics.h"

#include <array>
#include <cstdio>
#include <optional>

#include "hndp/kinematics.h"

namespace hndp::trainer::driver {
namespace {

// TCP positions along a trajectory, the start state first (an unreachable
// or non-finite point stays empty).
std::vector<std::optional<std::array<double, 3>>> ToolPath(const Task& task, const Scene& scene,
                                                           const JointTrajectory& tr) {
  std::vector<std::optional<std::array<double, 3>>> path;
  auto visit = [&](const double* q) {
    Pose p;
    if (ForwardKinematics(task.Robot(), q, &p))
      path.push_back(std::array<double, 3>{p.position[0], p.position[1], p.position[2]});
    else
      path.emplace_back();
  };
  visit(scene.start_q.data());
  for (int k = 0; k < tr.points(); ++k) visit(tr.point(k));
  return path;
}

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

// "t,dx,dy,dz": the time of the expert's lowest tool point (the dip of a
// scoop, the pour's hold) and there the model's tool point minus the
// expert's; ",,," if either is missing.
std::string ErrorAtExpertLow(const Task& task, const EvalTrial& t, double period) {
  JointTrajectory expert;
  try {
    expert = task.ExpertDemo(t.scene);
  } catch (const std::exception&) {
    return ",,,";  // the expert cannot plan every perturbed scene
  }
  const auto e = ToolPath(task, t.scene, expert);
  const auto m = ToolPath(task, t.scene, t.executed);
  size_t low = 0;
  for (size_t k = 0; k < e.size(); ++k)
    if (e[k] && (!e[low] || (*e[k])[2] < (*e[low])[2])) low = k;
  if (low >= m.size() || !m[low] || !e[low]) return ",,,";
  return Number(double(low) * period) + "," + Number((*m[low])[0] - (*e[low])[0]) + "," +
         Number((*m[low])[1] - (*e[low])[1]) + "," + Number((*m[low])[2] - (*e[low])[2]);
}

// A reason as one CSV field (quoted, inner quotes doubled).
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string SceneDiagnosticsCsv(const Task& task, const EvalResult& result) {
  std::vector<std::string> metrics;
  if (!result.details.empty())
    for (const auto& [name, value] : result.details.front().verdict.metrics)
      metrics.push_back(name);
  std::string out =
      "seed,location,success,reason,object_dx,object_dy,camera_dx,camera_dy,camera_dz,"
      "camera_roll,camera_pitch,camera_yaw,light_gain,light_bias,light_azimuth,noise_sigma,"
      "object_x,object_y,expert_low_t,error_dx,error_dy,error_dz";
  for (const std::string& m : metrics) out += "," + m;
  out += "\n";
  for (const EvalTrial& t : result.details) {
    const Scene& s = t.scene;
    const Perturbation& p = s.perturbation;
    out += std::to_string(s.seed) + "," + std::to_string(s.region) + "," +
           (t.verdict.success ? "1" : "0") + "," +
           Quoted(t.verdict.reasons.empty() ? "" : t.verdict.reasons.front());
    for (double v : {p.object_shift[0], p.object_shift[1], p.camera_shift[0], p.camera_shift[1],
                     p.camera_shift[2], p.camera_rotate[0], p.camera_rotate[1], p.camera_rotate[2],
                     p.light_gain, p.light_bias, p.light_azimuth, p.noise_sigma})
      out += "," + Number(v);
    out += "," + Number(s.object.x) + "," + Number(s.object.y) + "," +
           ErrorAtExpertLow(task, t, t.executed.period);
    for (const std::string& m : metrics) {
      out += ",";
      for (const auto& [name, value] : t.verdict.metrics)
        if (name == m) {
          out += Number(value);
          break;
        }
    }
    out += "\n";
  }
  return out;
}

}  // namespace hndp::trainer::driver
