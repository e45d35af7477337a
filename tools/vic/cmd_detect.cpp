// `vic detect DATASET`: detects the target (target.yaml) in every camera's images
// (mav0/camN/data.csv) and writes mav0/camN/corners.csv; an existing corners.csv is kept unless
// --redetect. One summary line per camera on stdout, progress on stderr.
#include <chrono>
#include <iostream>
#include <string>

#include "command.hpp"

namespace vic::cli {
namespace {

class DetectCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("DATASET", dataset_, "Dataset folder (EuRoC/ASL layout) with mav0/camN/data.csv and images")
        ->required();
    app.add_flag("--redetect", redetect_, "Detect again and replace an existing mav0/camN/corners.csv");
    app.add_option("--threads", threads_, "Worker threads (0: one per core)")->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--camchain", files_.camchain, "Kalibr camchain.yaml in place of the dataset's");
    app.add_option("--imu", files_.imu, "Kalibr imu.yaml in place of the dataset's");
    app.add_option("--target", files_.target, "Kalibr target.yaml in place of the dataset's");
  }

  int run() override {
    std::cerr << "loading " << dataset_ << std::endl;
    DatasetHandle dataset = DatasetHandle::load(dataset_, files_);
    for (size_t camera = 0; camera < dataset.camera_count(); ++camera) {
      const std::string name = dataset.camera(camera).name;
      std::cerr << "detecting the target in " << name << "'s images" << std::endl;
      const auto start = std::chrono::steady_clock::now();
      const std::string corners = dataset_ + "/mav0/" + name + "/corners.csv";
      size_t counts[VIC_DETECT_NUM_COUNTS] = {};
      const vic_status status = vic_detect_dataset(dataset.get(), camera, redetect_ ? 1 : 0, threads_,
                                                   corners.c_str(), VIC_DETECT_NUM_COUNTS, counts);
      if (status != VIC_OK) throw StatusError(status, vic_dataset_errmsg(dataset.get()));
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
};

const Registrar registrar("detect", "Detect the target in a dataset's images and write mav0/camN/corners.csv",
                          [] { return std::make_unique<DetectCommand>(); });

}  // namespace
}  // namespace vic::cli
