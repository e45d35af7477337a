// `vic detect DATASET`: detects the target (target.yaml) in every camera's images
// (mav0/camN/data.csv) and writes mav0/camN/corners.csv atomically; an existing corners.csv (an
// earlier detection, or a simulator's or pre-extracted corners) is kept unless --redetect. One
// summary line per camera on stdout, progress on stderr.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>

#include "command.hpp"
#include "detect_progress.hpp"

namespace vic::cli {
namespace {

class DetectCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("DATASET", dataset_, "Dataset folder (EuRoC/ASL layout) with mav0/camN/data.csv and images")
        ->required();
    app.add_flag("--redetect", redetect_,
                 "Detect even where mav0/camN/corners.csv exists and replace it (written atomically: a new "
                 "file renamed over the old one). Without it an existing corners.csv is kept as it is");
    app.add_option("--threads", threads_, "Worker threads (0: one per core)")->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--camchain", files_.camchain, "Kalibr camchain.yaml in place of the dataset's");
    app.add_option("--imu", files_.imu, "Kalibr imu.yaml in place of the dataset's");
    app.add_option("--target", files_.target, "Kalibr target.yaml in place of the dataset's");
    app.add_flag("-v,--verbose", verbose_,
                 "Progress on stderr every " + std::to_string(kProgressImages) +
                     " images (also without it when stderr is a terminal)");
  }

  int run() override {
    std::cerr << "loading " << dataset_ << std::endl;
    const DatasetHandle dataset = DatasetHandle::load(dataset_, files_);
    for (size_t camera = 0; camera < dataset.camera_count(); ++camera) {
      const std::string name = dataset.camera(camera).name;
      std::cerr << "detecting the target in " << name << "'s images" << std::endl;
      const auto start = std::chrono::steady_clock::now();
      const std::string corners = dataset_ + "/mav0/" + name + "/corners.csv";
      size_t counts[VIC_DETECT_NUM_COUNTS] = {};
      detect_camera_images(dataset, camera, redetect_, threads_, corners.c_str(), verbose_, counts);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (counts[VIC_DETECT_KEPT] != 0) {
        std::cerr << "vic: " << corners << " exists; kept it (--redetect replaces it)" << std::endl;
        std::cout << name << ": kept " << corners << " (" << counts[VIC_DETECT_FRAMES] << " frames, "
                  << counts[VIC_DETECT_CORNERS] << " corners)" << std::endl;
        continue;
      }
      std::cerr << "done in " << seconds << " s (" << counts[VIC_DETECT_IMAGES] / std::max(seconds, 1e-9)
                << " images/s)" << std::endl;
      std::cout << name << ": " << counts[VIC_DETECT_IMAGES] << " images, " << counts[VIC_DETECT_FRAMES]
                << " frames with the target, " << counts[VIC_DETECT_CORNERS] << " corners; rejected "
                << counts[VIC_DETECT_REJECTED_FRAMES] << " frames and " << counts[VIC_DETECT_DROPPED_POINTS]
                << " points; " << counts[VIC_DETECT_BLANK_IMAGES] << " blank images -> " << corners << std::endl;
    }
    return kExitOk;
  }

 private:
  std::string dataset_;
  DatasetFileOverrides files_;
  bool redetect_ = false;
  int threads_ = 0;
  bool verbose_ = false;
};

const Registrar registrar("detect",
                          "Detect the target in a dataset's images and write mav0/camN/corners.csv (an existing "
                          "one is kept unless --redetect)",
                          [] { return std::make_unique<DetectCommand>(); });

}  // namespace
}  // namespace vic::cli
