// `hndp kin fk`: forward kinematics of the Panda at given joint angles.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"
#include "hndp/io/comma_list.h"
#include "hndp/kinematics.h"

namespace {

struct KinOptions {
  std::string q;
  std::string tool = "0,0,0";
};

// Roll-pitch-yaw (x-y-z fixed axes, R = Rz(yaw) Ry(pitch) Rx(roll)), the
// convention libfranka/ROS users read.
double Clean(double x) { return std::fabs(x) < 5e-5 ? 0.0 : x; }  // no "-0.0000"

void PrintPose(const char* name, const hndp::Pose& p) {
  const double* r = p.rotation;
  const double roll = std::atan2(r[7], r[8]);
  const double pitch = std::atan2(-r[6], std::hypot(r[7], r[8]));
  const double yaw = std::atan2(r[3], r[0]);
  std::printf("%s position [m]: %.4f %.4f %.4f\n", name, Clean(p.position[0]), Clean(p.position[1]),
              Clean(p.position[2]));
  std::printf("%s rpy [rad]:    %.4f %.4f %.4f\n", name, Clean(roll), Clean(pitch), Clean(yaw));
  std::printf("%s z axis:       %.4f %.4f %.4f\n", name, Clean(r[2]), Clean(r[5]), Clean(r[8]));
}

void RunFk(const KinOptions& o) {
  const std::vector<double> q = hndp::io::ParseNumberList(o.q, "--q");
  if (q.size() != hndp::kPandaDof) {
    throw hndp::cli::UserError("--q: expected 7 joint angles (Panda j1..j7, rad), got " +
                               std::to_string(q.size()));
  }
  const std::vector<double> tool = hndp::io::ParseNumberList(o.tool, "--tool");
  if (tool.size() != 3) {
    throw hndp::cli::UserError("--tool: expected x,y,z in the flange frame [m], got " +
                               std::to_string(tool.size()) + " values");
  }
  hndp::RobotModel panda = hndp::PandaRobot();
  for (int i = 0; i < 3; ++i) panda.tool.position[i] = tool[i];
  for (int i = 0; i < hndp::kPandaDof; ++i) {
    if (q[i] < panda.limits[i].q_min || q[i] > panda.limits[i].q_max) {
      std::fprintf(stderr, "hndp: warning: --q: j%d = %.4f is outside [%.4f, %.4f]\n", i + 1, q[i],
                   panda.limits[i].q_min, panda.limits[i].q_max);
    }
  }
  hndp::Pose flange, tcp;
  if (!hndp::ForwardKinematics(panda, q.data(), &tcp, &flange)) {
    throw hndp::cli::UserError("--q: joint angles must be finite");
  }
  PrintPose("flange", flange);
  PrintPose("tool  ", tcp);
}

hndp::cli::Registrar reg("kin", [](CLI::App& app) {
  auto* kin = app.add_subcommand("kin", "Panda kinematics (modified DH, base frame, metres)");
  kin->require_subcommand(1);
  auto opts = std::make_shared<KinOptions>();
  auto* fk = kin->add_subcommand("fk", "print flange and tool pose at joint angles q");
  fk->add_option("--q", opts->q, "7 joint angles [rad], comma separated")->required();
  fk->add_option("--tool", opts->tool, "tool point in the flange frame x,y,z [m]")
      ->capture_default_str();
  fk->callback([opts] { RunFk(*opts); });
});

}  // namespace
