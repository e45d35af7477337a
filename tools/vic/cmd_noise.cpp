// `vic noise DATASET [--out imu.yaml] [--json]`: identifies the IMU noise model of a recording at rest
// (only DATASET/mav0/imu0/data.csv is read; DATASET may also be that CSV). stdout gets Kalibr's
// imu.yaml (or, with --out, a line naming the file written), or with --json the result object;
// progress and warnings go to stderr.
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"

namespace vic::cli {
namespace {

struct NoiseResultDeleter {
  void operator()(vic_noise_result* result) const noexcept { vic_noise_result_destroy(result); }
};
using NoiseResult = std::unique_ptr<vic_noise_result, NoiseResultDeleter>;

// Throws vic::StatusError with the result's message unless status is VIC_OK.
void check(const vic_noise_result* result, vic_status status) {
  if (status != VIC_OK) throw StatusError(status, vic_noise_result_errmsg(result));
}

// A getter that returns a string: NULL means it failed.
const char* check_text(const vic_noise_result* result, const char* text) {
  if (text == nullptr) throw StatusError(VIC_ERROR_INTERNAL, vic_noise_result_errmsg(result));
  return text;
}

class NoiseCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("DATASET", dataset_,
                   "Static IMU recording: a dataset folder (mav0/imu0/data.csv) or that CSV file")
        ->required();
    app.add_option("--out", out_, "Write Kalibr's imu.yaml to this file (atomically)");
    app.add_flag("--json", json_,
                 "Print the result as JSON: the imu.yaml keys, per-axis values with 95 % intervals, "
                 "the Allan curves and the fit, warnings");
  }

  int run() override {
    std::cerr << "identifying the IMU noise of " << dataset_ << std::endl;
    const auto start = std::chrono::steady_clock::now();
    vic_noise_result* raw = nullptr;
    const vic_status status = vic_noise_identify_path(dataset_.c_str(), &raw);
    if (status != VIC_OK) throw StatusError(status, vic_last_errmsg());
    const NoiseResult result(raw);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "done in " << seconds << " s" << std::endl;

    const size_t warnings = vic_noise_result_warning_count(result.get());
    for (size_t i = 0; i < warnings; ++i) {
      std::cerr << "vic: warning: " << check_text(result.get(), vic_noise_result_warning(result.get(), i))
                << std::endl;
    }
    if (!out_.empty()) check(result.get(), vic_noise_result_write_imu_yaml(result.get(), out_.c_str()));
    if (json_) {
      std::cout << check_text(result.get(), vic_noise_result_json(result.get())) << std::endl;
    } else if (!out_.empty()) {
      std::cout << "wrote " << out_ << std::endl;
    } else {
      std::cout << check_text(result.get(), vic_noise_result_imu_yaml(result.get()));
    }
    return kExitOk;
  }

 private:
  std::string dataset_;
  std::string out_;
  bool json_ = false;
};

const Registrar registrar("noise",
                          "Identify the IMU noise model (Kalibr imu.yaml) from a static recording: "
                          "Allan deviation and maximum likelihood",
                          [] { return std::make_unique<NoiseCommand>(); });

}  // namespace
}  // namespace vic::cli
