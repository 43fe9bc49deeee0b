// libFuzzer target: a dataset folder (`hndp train --data DIR`) read by
// LoadDataset, then every observation image decoded by Dataset::LoadImage.
// The input is dataset.json, optionally followed by a line
// "--- demo.csv ---" and the text of the regions' demo CSV (without it a
// valid 2-joint demo is used). The folder also holds images/rgb.png (8x8
// colour) and images/gray.png (8x8 grey) for the observations to name. A bad
// dataset must end in DatasetError; what loads is consistent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "fuzz_scratch.h"
#include "hndp/trainer/dataset.h"

namespace {

namespace t = hndp::trainer;

const char kSeparator[] = "\n--- demo.csv ---\n";
const char kDefaultDemo[] = "t,j1,j2\n0,0,0\n0.02,0.1,0.1\n0.04,0.2,0.2\n0.06,0.3,0.3\n";

void WritePng(const hndp::fuzz::ScratchFolder& scratch, const std::string& name, int type) {
  cv::Mat m(8, 8, type);
  cv::randu(m, 0, 255);
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", m, bytes)) std::abort();
  scratch.Write(name, bytes.data(), bytes.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hndp::fuzz::ScratchFolder scratch("dataset");
  static const bool images = (WritePng(scratch, "images/rgb.png", CV_8UC3),
                              WritePng(scratch, "images/gray.png", CV_8UC1), true);
  (void)images;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t cut = input.find(kSeparator);
  scratch.Write("dataset.json", input.substr(0, cut));
  scratch.Write("demo.csv", cut == std::string::npos ? std::string(kDefaultDemo)
                                                     : input.substr(cut + sizeof kSeparator - 1));
  t::Dataset d;
  try {
    d = t::LoadDataset(scratch.path());
  } catch (const t::DatasetError&) {
    return 0;
  }
  if (d.regions.empty() || d.joint_names.size() != size_t(d.robot.dof)) std::abort();
  for (const t::DatasetRegion& r : d.regions) {
    if (r.demo.dof() != d.robot.dof || r.observations.empty()) std::abort();
    (void)t::TrajectoryFromDemo(r.demo);
    for (const t::DatasetObservation& o : r.observations) {
      if (o.joint_state.size() != size_t(d.robot.dof)) std::abort();
      try {
        const cv::Mat m = d.LoadImage(o);
        if (m.cols != d.image.width || m.rows != d.image.height || m.channels() != d.image.channels)
          std::abort();
      } catch (const t::DatasetError&) {
      }
    }
  }
  return 0;
}
