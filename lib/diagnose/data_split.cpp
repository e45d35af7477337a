#include "diagnose/data_split.hpp"

#include <cmath>

#include "common/error.hpp"

namespace vic {

DatasetSplit split_dataset(const Dataset& dataset, double estimation_fraction) {
  const std::string corners = dataset.root.empty() ? std::string() : dataset.root + "/mav0/cam0/corners.csv";
  if (dataset.cameras.empty()) throw_bad_input(dataset.root, 0, "the dataset has no camera");
  const std::vector<Frame>& frames = dataset.cameras[0].frames;
  if (frames.size() < 20) {
    throw_bad_input(corners, 0, "only " + std::to_string(frames.size()) +
                                    " frames see the target; the diagnosis needs at least 20 to keep a validation part");
  }
  const double t0 = static_cast<double>(frames.front().t_ns), t1 = static_cast<double>(frames.back().t_ns);
  DatasetSplit s;
  s.split_ns = static_cast<int64_t>(std::llround(t0 + estimation_fraction * (t1 - t0)));
  s.estimation = dataset;
  s.validation = dataset;
  for (Dataset* part : {&s.estimation, &s.validation}) {
    for (CameraStream& cam : part->cameras) {
      cam.frames.clear();
      cam.images.clear();
    }
  }
  for (size_t c = 0; c < dataset.cameras.size(); ++c) {
    for (const Frame& f : dataset.cameras[c].frames) {
      (f.t_ns < s.split_ns ? s.estimation : s.validation).cameras[c].frames.push_back(f);
    }
  }
  return s;
}

}  // namespace vic
