// `vic simulate --images` (lib/sim/render_frames.hpp): the images written for a simulation, detected
// again, give back the simulator's own (noise-free) corners, global and rolling shutter alike: the
// renderer's exposure times and poses are those of the simulator's projection.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "detect/detect_dataset.hpp"
#include "io/euroc.hpp"
#include "sim/render_frames.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulator.hpp"
#include "test_io_util.hpp"

namespace vic {
namespace {

class RenderFrames : public test::IoTest {
 protected:
  // Simulates `config` with images into the test's folder; returns the simulator's corners.
  std::vector<Frame> simulate_with_images(const std::string& config) {
    const SimOutput out = simulate(parse_sim_config(config + "images: true\npixel_noise_px: 0\n", "test"));
    write_simulation(out, dir_.string());
    return out.dataset.cameras[0].frames;
  }

  // Detects the images again and compares with the simulator's corners.
  void expect_detections_are_the_simulated_corners(const std::vector<Frame>& simulated) {
    Dataset d = load_dataset(dir_.string());
    ASSERT_EQ(d.cameras[0].frames.size(), simulated.size());  // the simulator's corners.csv
    const size_t images = d.cameras[0].images.size();
    for (const ImageRef& ref : d.cameras[0].images) {
      EXPECT_TRUE(std::filesystem::exists(dir_ / "mav0/cam0/data" / ref.filename)) << ref.filename;
    }
    const CameraDetectionStats stats = detect_camera(&d, 0, DetectOptions(), 0);
    EXPECT_EQ(stats.images, images);
    std::map<std::pair<int64_t, int32_t>, Observation> detected;
    for (const Frame& f : d.cameras[0].frames) {
      for (const Observation& o : f.observations) detected[{f.t_ns, o.point_id}] = o;
    }
    size_t total = 0, found = 0;
    double sum_sq = 0.0;
    for (const Frame& f : simulated) {
      for (const Observation& o : f.observations) {
        ++total;
        const auto it = detected.find({f.t_ns, o.point_id});
        if (it == detected.end()) continue;
        ++found;
        EXPECT_EQ(it->second.p_T, o.p_T) << "frame " << f.t_ns << " point " << o.point_id;
        const double e = (it->second.uv - o.uv).norm();
        EXPECT_LT(e, 0.3) << "frame " << f.t_ns << " point " << o.point_id;
        sum_sq += e * e;
      }
    }
    EXPECT_GE(static_cast<double>(found) / total, 0.98);
    EXPECT_LT(std::sqrt(sum_sq / found), 0.1);  // px, both axes together
  }
};

TEST_F(RenderFrames, GlobalShutterImagesGiveTheSimulatedCorners) {
  expect_detections_are_the_simulated_corners(simulate_with_images("duration_s: 1.0\n"));
}

TEST_F(RenderFrames, RollingShutterImagesGiveTheSimulatedCorners) {
  // 80 us per row: the bottom row is exposed 38 ms after the top one.
  expect_detections_are_the_simulated_corners(simulate_with_images("duration_s: 1.0\nline_delay: 8.0e-5\n"));
}

// The simulator views a checkerboard from the side its ids are numbered for (z into the board, id 0
// at the top-left as the camera sees it): detection gives the simulator's ids and target positions,
// not their mirror images.
TEST_F(RenderFrames, CheckerboardImagesGiveTheSimulatedIdsAndPositions) {
  const std::vector<Frame> simulated = simulate_with_images(
      "duration_s: 1.0\ntarget:\n  target_type: checkerboard\n  targetRows: 6\n  targetCols: 7\n"
      "  rowSpacingMeters: 0.06\n  colSpacingMeters: 0.06\n");
  ASSERT_FALSE(simulated.empty());
  expect_detections_are_the_simulated_corners(simulated);
}

TEST_F(RenderFrames, SameConfigurationSameImages) {
  simulate_with_images("duration_s: 1.0\n");
  const std::string first = (dir_ / "mav0/cam0/data").string();
  const std::vector<ImageRef> refs = sim_image_refs(parse_sim_config("duration_s: 1.0\n", "test"));
  ASSERT_FALSE(refs.empty());
  const cv::Mat a = read_gray_image(first + "/" + refs[3].filename);
  std::filesystem::remove_all(dir_);
  simulate_with_images("duration_s: 1.0\n");
  const cv::Mat b = read_gray_image(first + "/" + refs[3].filename);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace vic
