// `hndp model init`, `hndp inspect`, `hndp infer`: model files without a trainer.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "cli.h"
#include "hndp/io/atomic_file.h"
#include "hndp/io/comma_list.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/utc_time.h"
#include "hndp/version.h"

namespace {

using hndp::cli::Format;
using hndp::cli::UserError;

// ---------------------------------------------------------------- model init

struct InitOptions {
  std::string task;
  uint64_t seed = 1;
  std::string out;
};

void RunInit(const InitOptions& o) {
  hndp::Task task;
  if (!hndp::ParseTask(o.task, &task))
    throw UserError("--task: '" + o.task + "' is not one of scoop, pour, write");
  hndp::ModelSpec spec = hndp::DefaultModelSpec(task, hndp::PandaRobotSpec());
  hndp::FillRandomWeights(&spec, o.seed);
  spec.trainer_version = "hndp " HNDP_VERSION_STRING " model init";
  spec.created_utc = hndp::trainer::UtcNow();
  const hndp::Status s = hndp::WriteModelFile(spec, o.out);
  if (!s.ok()) throw UserError(s.message());
  hndp::Model m;
  const hndp::Status l = hndp::Model::Load(o.out.c_str(), &m);
  if (!l.ok()) throw UserError(l.message());
  std::printf("wrote %s: %s, %dx%dx%d input, %zu parameters, hash %016" PRIx64 "\n", o.out.c_str(),
              spec.name.c_str(), m.image().width, m.image().height, m.image().channels,
              m.parameter_count(), m.content_hash());
}

// ---------------------------------------------------------------- inspect

std::string ShapeText(const hndp::Shape& s) {
  return s.spatial ? Format("%dx%dx%d", s.h, s.w, s.c) : Format("%d", s.c);
}

// A state-input model's input: the normaliser element by element (three to a
// line: index, what the plan reads there (q1 = joint 1 position), mean, sd).
void PrintStateInput(const hndp::Model& m) {
  const hndp::StateInputInfo& in = m.state_input();
  const int dof = m.dof(), qo = in.joint_position_offset, vo = in.joint_velocity_offset;
  std::printf(
      "input:      state vector of %d values, x = clamp((s - mean) / sd, %g, %g), "
      "sd = sqrt(var + %g)\n",
      in.size, -in.clip, in.clip, in.epsilon);
  std::printf("            the plan starts at q = s[%d..%d], dq = s[%d..%d]; per value: mean, sd\n",
              qo, qo + dof - 1, vo, vo + dof - 1);
  for (int i = 0; i < in.size; ++i) {
    std::string role;
    if (i >= qo && i < qo + dof) role = Format("q%d", i - qo + 1);
    if (i >= vo && i < vo + dof) role = Format("dq%d", i - vo + 1);
    std::printf("%s s[%2d] %-4s %7.3g %7.3g", i % 3 ? "  " : "           ", i, role.c_str(),
                in.mean[i], std::sqrt(in.variance[i] + in.epsilon));
    if (i % 3 == 2 || i + 1 == in.size) std::printf("\n");
  }
}

void PrintImageInput(const hndp::ImageSpec& im) {
  std::printf("image:      %dx%dx%d %s, x = (p/255 - mean) / std, mean [", im.width, im.height,
              im.channels, im.format == hndp::PixelFormat::kGray8 ? "gray8" : "rgb8");
  for (int c = 0; c < im.channels; ++c) std::printf("%s%g", c ? " " : "", im.mean[c]);
  std::printf("], std [");
  for (int c = 0; c < im.channels; ++c) std::printf("%s%g", c ? " " : "", im.std[c]);
  std::printf("]\n            camera images up to %dx%d, bilinear (half-pixel) resize\n",
              im.max_input_width, im.max_input_height);
}

void RunInspect(const std::string& path) {
  auto m = hndp::cli::LoadModel(path);
  const hndp::Provenance& p = m->provenance();
  const bool state = m->input_kind() == hndp::InputKind::kState;
  std::printf("model:      %s (%zu bytes, schema v%u, content hash %016" PRIx64 " verified)\n",
              path.c_str(), m->file_bytes(), m->schema_version(), m->content_hash());
  std::printf("name:       %s\n", m->name());
  std::printf("provenance: trainer '%s', dataset '%s', task '%s', seed %" PRIu64 ", created %s\n",
              p.trainer_version, p.dataset_id, p.task, p.seed, p.created_utc);
  if (state)
    PrintStateInput(*m);
  else
    PrintImageInput(m->image());
  std::printf("layers:\n  %-3s %-16s %-24s %-12s %-12s %10s %9s\n", "#", "name", "kind", "input",
              "output", "params", "MFLOP");
  for (int i = 0; i < m->layer_count(); ++i) {
    const hndp::LayerInfo& L = m->layer(i);
    std::string kind = hndp::LayerKindName(L.kind);
    size_t params = 0;
    if (L.kind == hndp::LayerKind::kConv2D) {
      kind += Format(" %dx%d/%d pad %d", L.kernel_h, L.kernel_w, L.stride, L.padding);
      params = L.weight_count + size_t(L.output.c);
    } else if (L.kind == hndp::LayerKind::kDense) {
      params = L.weight_count + size_t(L.output.c);
    } else if (L.kind == hndp::LayerKind::kSpatialSoftmax) {
      kind += Format(" t=%g", L.temperature);
      params = 1;
    } else if (L.kind == hndp::LayerKind::kRobotStateConcat) {
      kind += Format(" +%s%s", L.joint_positions ? "q" : "", L.tool_position ? "+tool xyz" : "");
    }
    std::printf("  %-3d %-16s %-24s %-12s %-12s %10zu %9.3f\n", i, L.name, kind.c_str(),
                ShapeText(L.input).c_str(), ShapeText(L.output).c_str(), params, 2 * L.macs / 1e6);
  }
  const hndp::HeadInfo& h = m->head();
  if (h.kind == hndp::HeadKind::kNdp) {
    std::printf(
        "head:       NDP, %d joints x (goal + %d weights); DMP a_x %g a_z %g tau %g, %d "
        "sub-step(s) "
        "per point, forcing %s\n",
        h.dof, h.n_basis, h.a_x, h.a_z, h.tau, h.substeps,
        h.forcing_scaled ? "scaled" : "unscaled");
    std::printf("            goal = %s + goal_scale * out, w = weight_scale * out\n",
                state ? "y0" : "q");
  } else {
    std::printf("head:       vanilla, %d-term time basis per joint, y = q + traj_scale * B o\n",
                h.basis_size);
  }
  std::printf("%s %d points every %g s (%.2f s)%s\n",
              state ? "plan:      " : "trajectory:", h.points, h.control_period,
              h.points * h.control_period,
              state ? ", one chunk of a continuing motion (InferState)" : "");
  const hndp::RobotModel& r = m->robot();
  std::printf("robot:      %s, %d joints (modified DH), tool offset %.4f %.4f %.4f m\n",
              m->robot_name(), r.dof, r.tool.position[0], r.tool.position[1], r.tool.position[2]);
  std::printf("  %-6s %9s %9s %9s %9s %9s %9s %9s\n", "joint", "q_min", "q_max", "v_max", "a_max",
              "j_max", h.kind == hndp::HeadKind::kNdp ? "goal_sc" : "traj_sc",
              h.kind == hndp::HeadKind::kNdp ? "w_scale" : "");
  for (int j = 0; j < r.dof; ++j) {
    const hndp::JointLimits& l = r.limits[j];
    const double gs = h.kind == hndp::HeadKind::kNdp ? h.goal_scale[j] : h.traj_scale[j];
    std::printf("  %-6s %9.4f %9.4f %9.4g %9.4g %9.4g %9.4g", m->joint_name(j), l.q_min, l.q_max,
                l.v_max, l.a_max, l.j_max, gs);
    if (h.kind == hndp::HeadKind::kNdp) std::printf(" %9.4g", h.weight_scale[j]);
    std::printf("\n");
  }
  std::printf("arena:      %zu bytes (%.2f MiB) per policy; %zu parameters; %.3f GFLOP per infer\n",
              m->arena_bytes(), m->arena_bytes() / 1048576.0, m->parameter_count(),
              2 * m->total_macs() / 1e9);
}

// ---------------------------------------------------------------- infer

struct InferOptions {
  std::string model, image, joints, state, out, plot;
};

cv::Mat ReadImage(const std::string& path, int channels) {
  cv::Mat img =
      hndp::trainer::ReadImageFile(path, channels == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (channels == 3) cv::cvtColor(img, img, cv::COLOR_BGR2RGB);  // models take RGB order
  return img;
}

std::string TrajectoryCsv(const hndp::Model& m, const hndp::TrajectoryView& t) {
  std::string csv = "t";
  for (int d = 0; d < t.dof; ++d) csv += std::string(",") + m.joint_name(d);
  csv += "\n";
  for (int j = 0; j < t.points; ++j) {
    csv += Format("%.6g", (j + 1) * t.period);
    for (int d = 0; d < t.dof; ++d) csv += Format(",%.9g", double(t.q(j, d)));
    csv += "\n";
  }
  return csv;
}

// One panel per joint: q(t) - q(0) in mrad, shared time axis.
cv::Mat PlotTrajectory(const hndp::Model& m, const hndp::TrajectoryView& t, const double* q0) {
  const int panel_h = 90, width = 900, left = 90, right = 20, top = 30;
  cv::Mat img(top + panel_h * t.dof + 30, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, Format("%s: %d points, %.2f s", m.name(), t.points, t.points * t.period),
              {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  const cv::Scalar colors[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}};
  for (int d = 0; d < t.dof; ++d) {
    double lo = 0, hi = 0;
    for (int j = 0; j < t.points; ++j) {
      const double v = 1e3 * (t.q(j, d) - q0[d]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo < 1e-6) hi = lo + 1;
    const int y0 = top + d * panel_h, plot_w = width - left - right;
    cv::rectangle(img, {left, y0 + 5}, {width - right, y0 + panel_h - 5}, {200, 200, 200});
    cv::putText(img, Format("%s [mrad]", m.joint_name(d)), {5, y0 + panel_h / 2},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, Format("%+.1f", hi), {left - 55, y0 + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                {90, 90, 90}, 1, cv::LINE_AA);
    cv::putText(img, Format("%+.1f", lo), {left - 55, y0 + panel_h - 8}, cv::FONT_HERSHEY_SIMPLEX,
                0.35, {90, 90, 90}, 1, cv::LINE_AA);
    std::vector<cv::Point> pts;
    for (int j = 0; j < t.points; ++j) {
      const double v = 1e3 * (t.q(j, d) - q0[d]);
      const int x = left + int(double(j) / std::max(1, t.points - 1) * plot_w);
      const int y = y0 + panel_h - 8 - int((v - lo) / (hi - lo) * (panel_h - 16));
      pts.emplace_back(x, y);
    }
    cv::polylines(img, pts, false, colors[d % 7], 2, cv::LINE_AA);
  }
  cv::putText(img, Format("t [s]: 0 .. %.2f", t.points * t.period),
              {left, top + panel_h * t.dof + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
              cv::LINE_AA);
  return img;
}

void RunInfer(const InferOptions& o) {
  hndp::cli::CheckOutputPath(o.out, "--out");
  if (!o.plot.empty()) hndp::cli::CheckOutputPath(o.plot, "--plot");
  if (o.state.empty() == o.image.empty())
    throw UserError("infer: give --image and --joints (image models) or --state (state models)");
  auto model = hndp::cli::LoadModel(o.model);
  const int dof = model->dof();
  std::vector<double> q, state;  // q: the plan's start (the plot's zero)
  cv::Mat img;
  if (!o.state.empty()) {
    if (!o.joints.empty()) throw UserError("--joints: a state model reads q from --state");
    if (model->input_kind() != hndp::InputKind::kState)
      throw UserError(
          Format("--state: model '%s' takes an image (give --image and --joints)", model->name()));
    state = hndp::io::ParseNumberList(o.state, "--state");
    const hndp::StateInputInfo& in = model->state_input();
    if (int(state.size()) != in.size)
      throw UserError(Format("--state: the model takes %d values, got %zu", in.size, state.size()));
    q.assign(state.begin() + in.joint_position_offset,
             state.begin() + in.joint_position_offset + dof);
  } else {
    q = hndp::io::ParseNumberList(o.joints, "--joints");
    if (int(q.size()) != dof)
      throw UserError(
          Format("--joints: the model's robot has %d joints, got %zu values", dof, q.size()));
    img = ReadImage(o.image, model->image().channels);
  }
  std::unique_ptr<hndp::Policy> policy;
  hndp::Status s = hndp::Policy::Create(model, &policy);
  if (!s.ok()) throw UserError(s.message());
  hndp::TrajectoryView t;
  s = state.empty() ? policy->Infer(hndp::ImageView{img.data, img.cols, img.rows, img.channels(),
                                                    img.step[0]},
                                    hndp::JointState{q.data(), nullptr, dof}, &t)
                    : policy->InferState(hndp::StateView{state.data(), int(state.size())}, &t);
  if (s.code() == hndp::StatusCode::kUnsafeTrajectory) {
    const hndp::SafetyReport& r = policy->safety_report();
    std::fprintf(stderr, "hndp: unsafe: %d limit violation(s), nothing written; first %d:\n",
                 r.violation_count, r.reported);
    char line[200];
    for (int i = 0; i < r.reported; ++i) {
      hndp::FormatViolation(r.violations[i], model->joint_name(r.violations[i].joint), line,
                            sizeof line);
      std::fprintf(stderr, "  %s\n", line);
    }
    throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
  }
  if (!s.ok()) throw UserError(Format("%s [%s]", s.message(), hndp::StatusCodeName(s.code())));

  const std::string csv = TrajectoryCsv(*model, t);
  hndp::io::WriteFileAtomic(o.out, csv);
  if (!o.plot.empty()) {
    std::vector<uint8_t> png;
    if (!cv::imencode(".png", PlotTrajectory(*model, t, q.data()), png))
      throw UserError(o.plot + ": cannot encode the plot");
    hndp::io::WriteFileAtomic(
        o.plot, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
  const hndp::SafetyReport& r = policy->safety_report();
  const hndp::RobotModel& robot = model->robot();
  double worst = 0;
  int worst_joint = 0;
  for (int d = 0; d < dof; ++d) {
    const double v = r.peak_velocity[d] / robot.limits[d].v_max;
    if (v > worst) worst = v, worst_joint = d;
  }
  const std::string input = state.empty() ? Format("image %dx%d", img.cols, img.rows)
                                          : Format("state of %zu values", state.size());
  std::printf("%d points x %d joints over %.2f s (%s, %s kernels) -> %s%s%s\n", t.points, t.dof,
              t.points * t.period, input.c_str(), policy->kernel_name(), o.out.c_str(),
              o.plot.empty() ? "" : ", ", o.plot.c_str());
  std::printf("safety: ok; peak velocity %.1f%% of the limit (%s)\n", 100 * worst,
              model->joint_name(worst_joint));
}

hndp::cli::Registrar model_reg("model", [](CLI::App& app) {
  auto* model = app.add_subcommand("model", "create model files without a trainer");
  model->require_subcommand(1);
  auto o = std::make_shared<InitOptions>();
  auto* init = model->add_subcommand(
      "init", "write a valid model with small random weights (tests, benchmarks, bring-up)");
  init->add_option("--task", o->task, "scoop | pour | write")->required();
  init->add_option("--seed", o->seed, "random seed (same seed, same weights)")
      ->capture_default_str();
  init->add_option("--out", o->out, "output .hndp file")->required();
  init->callback([o] { RunInit(*o); });
});

hndp::cli::Registrar inspect_reg("inspect", [](CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto* c = app.add_subcommand("inspect",
                               "verify a model file and print its layers, shapes, "
                               "arena, limits, hash and provenance");
  c->add_option("model", *path, ".hndp file")->required();
  c->callback([path] { RunInspect(*path); });
});

hndp::cli::Registrar infer_reg("infer", [](CLI::App& app) {
  auto o = std::make_shared<InferOptions>();
  auto* c = app.add_subcommand("infer",
                               "run a model on one image at a joint state (or a state model on "
                               "one state vector); write the checked trajectory as CSV "
                               "(t,j1..jN)");
  c->add_option("--model", o->model, ".hndp file")->required();
  c->add_option("--image", o->image, "camera image (PNG/JPEG, any size up to the model's max)");
  c->add_option("--joints", o->joints,
                "measured joint positions q1,..,qN [rad] (robot at rest; with --image)");
  c->add_option("--state", o->state,
                "state model: the observation s1,..,sN (q and dq inside it; instead of --image)");
  c->add_option("--out", o->out, "trajectory CSV")->required();
  c->add_option("--plot", o->plot, "also draw the trajectory to this PNG");
  c->callback([o] { RunInfer(*o); });
});

}  // namespace
