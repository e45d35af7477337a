// `vic calibrate DATASET`: calibrates a dataset folder; --json prints the result object on stdout.
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "command.hpp"

namespace vic::cli {
namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string format_row_major(const double* values, int rows, int cols, const char* indent) {
  std::ostringstream out;
  out << std::setprecision(9);
  for (int r = 0; r < rows; ++r) {
    out << indent << "[";
    for (int c = 0; c < cols; ++c) out << (c > 0 ? ", " : "") << std::setw(14) << values[r * cols + c];
    out << "]\n";
  }
  return out.str();
}

// A short human-readable report of the result (the full object is --json).
void print_summary(const ResultHandle& result) {
  std::cout << "backend " << result.backend() << ", IMU model " << result.imu_model() << ", "
            << (result.converged() ? "converged" : "NOT converged") << " after " << result.iterations()
            << " iterations (" << result.runtime_s() << " s)\n";
  for (size_t camera = 0; camera < result.camera_count(); ++camera) {
    const Matrix4 T_cam_imu = result.T_cam_imu(camera);
    const Sigmas sigmas = result.sigmas(camera);
    std::cout << "camera " << camera << " T_cam_imu:\n" << format_row_major(T_cam_imu.data(), 4, 4, "  ");
    std::cout << "  timeshift_cam_imu " << result.timeshift_cam_imu(camera) << " s (sigma " << sigmas.timeshift_s
              << " s)\n";
    const std::optional<double> line_delay = result.line_delay(camera);
    if (line_delay) std::cout << "  line_delay " << *line_delay << " s/row\n";
    std::cout << "  sigma_rotation_rad " << format_row_major(sigmas.rotation_rad.data(), 1, 3, "")
              << "  sigma_translation_m " << format_row_major(sigmas.translation_m.data(), 1, 3, "");
  }
  std::cout << "reprojection RMS " << result.reprojection_rms_px() << " px, normalized cost "
            << result.normalized_cost() << std::endl;
}

class CalibrateCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("DATASET", dataset_, "Dataset folder (EuRoC/ASL layout)")->required();
    app.add_option("--backend", backend_, "Estimator")
        ->check(CLI::IsMember({backend_name(VIC_BACKEND_BATCH_ML), backend_name(VIC_BACKEND_EKF_PEM)}))
        ->capture_default_str();
    app.add_option("--imu-model", imu_model_, "IMU model")
        ->check(CLI::IsMember({imu_model_name(VIC_IMU_CALIBRATED), imu_model_name(VIC_IMU_SCALE_MISALIGNMENT),
                               imu_model_name(VIC_IMU_SCALE_MISALIGNMENT_GSENS)}))
        ->capture_default_str();
    app.add_flag("--no-timeshift", no_timeshift_, "Do not estimate the camera-IMU time shift");
    app.add_option("--max-iterations", max_iterations_, "Iteration limit of the estimator")
        ->check(CLI::PositiveNumber);
    app.add_flag("--json", json_, "Print the result object (JSON) on stdout");
    app.add_option("--out", out_, "Write the result to FILE (YAML if it ends in .yaml or .yml, else JSON)");
    app.add_option("--camchain", files_.camchain, "Kalibr camchain.yaml in place of the dataset's");
    app.add_option("--imu", files_.imu, "Kalibr imu.yaml in place of the dataset's");
    app.add_option("--target", files_.target, "Kalibr target.yaml in place of the dataset's");
    app.add_flag("-v,--verbose", verbose_, "Progress on stderr");
  }

  int run() override {
    CalibratorHandle calibrator = CalibratorHandle::create(backend_from_name(backend_));
    calibrator.set_imu_model(imu_model_from_name(imu_model_));
    calibrator.set_estimate_timeshift(!no_timeshift_);
    if (max_iterations_ > 0) calibrator.set_max_iterations(max_iterations_);
    calibrator.set_verbose(verbose_);

    std::cerr << "loading " << dataset_ << std::endl;
    const DatasetHandle dataset = DatasetHandle::load(dataset_, files_);
    std::cerr << "calibrating with " << backend_ << " (" << imu_model_ << ")" << std::endl;
    const ResultHandle result = calibrator.run(dataset);

    if (!out_.empty()) {
      if (ends_with(out_, ".yaml") || ends_with(out_, ".yml")) {
        result.write_yaml(out_);
      } else {
        result.write_json(out_);
      }
      std::cerr << "wrote " << out_ << std::endl;
    }
    if (json_) {
      std::cout << result.json() << std::endl;
    } else {
      print_summary(result);
    }
    return kExitOk;
  }

 private:
  std::string dataset_;
  std::string backend_ = "batch-ml";
  std::string imu_model_ = "calibrated";
  bool no_timeshift_ = false;
  int max_iterations_ = 0;
  bool json_ = false;
  std::string out_;
  DatasetFileOverrides files_;
  bool verbose_ = false;
};

const Registrar registrar("calibrate", "Calibrate camera-IMU extrinsics, time shift and IMU intrinsics",
                          [] { return std::make_unique<CalibrateCommand>(); });

}  // namespace
}  // namespace vic::cli
