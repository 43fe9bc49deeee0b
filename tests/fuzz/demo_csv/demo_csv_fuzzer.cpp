// libFuzzer target: a demonstration or trajectory CSV (dataset demos,
// `hndp dmp fit --demo`, `--trajectory t.csv`): ParseDemoCsv (what ReadDemoCsv
// calls on the file's bytes), and for a text it accepts ReadTrajectoryCsv on
// the file (a text ParseDemoCsv refuses, ReadTrajectoryCsv refuses the same
// way; writing only those keeps the target fast). A bad file must end in
// FileFormatError; a demo accepted has what its header promised and can be
// resampled.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_scratch.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/demo_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace t = hndp::trainer;
  static const hndp::fuzz::ScratchFolder scratch("demo_csv");
  try {
    const t::Demo demo =
        t::ParseDemoCsv(std::string(reinterpret_cast<const char*>(data), size), "demo.csv");
    if (demo.dof() < 1 || demo.rows() < 3 ||
        demo.q.size() != size_t(demo.rows()) * size_t(demo.dof()))
      std::abort();
    for (int k = 1; k < demo.rows(); ++k)
      if (!(demo.t[size_t(k)] > demo.t[size_t(k - 1)])) std::abort();
    for (double v : t::ResampleDemo(demo, 16))
      if (!std::isfinite(v)) std::abort();
  } catch (const t::FileFormatError&) {
    return 0;
  }
  try {
    const std::string path = scratch.Write("demo.csv", data, size);
    const t::JointTrajectory traj = t::ReadTrajectoryCsv(path, t::Scene{});
    if (traj.points() != t::kDemoPoints) std::abort();
  } catch (const t::FileFormatError&) {
  }
  return 0;
}
