// A downstream program: builds a small model with the model builder, loads
// it, runs Policy::Infer on a synthetic image and prints what came out. Built
// twice by tests/cli/package: against the build tree and against an installed
// package; both outputs must be identical.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/version.h"

int main() {
  if (std::strcmp(hndp::Version(), HNDP_VERSION_STRING) != 0) {
    std::fprintf(stderr, "probe: header version %s but library %s\n", HNDP_VERSION_STRING,
                 hndp::Version());
    return 1;
  }
  hndp::ModelSpec spec = hndp::SmallModelSpec(hndp::PandaRobotSpec());
  hndp::FillRandomWeights(&spec, 7);
  const std::vector<uint8_t> bytes = hndp::BuildModel(spec);

  auto model = std::make_shared<hndp::Model>();
  hndp::Status s = hndp::Model::LoadBytes(bytes.data(), bytes.size(), model.get());
  if (!s.ok()) {
    std::fprintf(stderr, "probe: load: %s\n", s.message());
    return 1;
  }
  std::unique_ptr<hndp::Policy> policy;
  hndp::PolicyOptions options;
  options.reference_kernels = true;  // same numbers on every CPU
  s = hndp::Policy::Create(model, &policy, options);
  if (!s.ok()) {
    std::fprintf(stderr, "probe: create: %s\n", s.message());
    return 1;
  }

  // A 40x30 RGB gradient (the model resizes it to its 16x16 input).
  const int w = 40, h = 30;
  std::vector<uint8_t> pixels(size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        pixels[(size_t(y) * w + x) * 3 + c] = uint8_t((x * 6 + y * 3 + c * 40) & 255);
  hndp::ImageView image;
  image.data = pixels.data();
  image.width = w;
  image.height = h;
  image.channels = 3;
  const double home[7] = {0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398};
  hndp::JointState state;
  state.position = home;
  state.dof = 7;

  hndp::TrajectoryView traj;
  s = policy->Infer(image, state, &traj);
  if (!s.ok()) {
    std::fprintf(stderr, "probe: infer: %s\n", s.message());
    return 1;
  }
  std::printf("hndp %s model %016" PRIx64 " points %d dof %d\n", hndp::Version(),
              model->content_hash(), traj.points, traj.dof);
  for (int p : {0, traj.points / 2, traj.points - 1}) {
    std::printf("point %d:", p);
    for (int j = 0; j < traj.dof; ++j) {
      if (!std::isfinite(traj.q(p, j))) return 1;
      std::printf(" %.9g", double(traj.q(p, j)));
    }
    std::printf("\n");
  }
  return 0;
}
