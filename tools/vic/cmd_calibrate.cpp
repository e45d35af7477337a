// `vic calibrate DATASET`: calibrates a dataset folder; --json prints the result object on stdout,
// --kalibr-out writes Kalibr's files, --gate checks quality gates (exit 3 when one fails).
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "detect_progress.hpp"

namespace vic::cli {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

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
  const ImuResiduals imu = result.imu_residuals();
  std::cout << "IMU residual RMS " << imu.gyro_rms_rad_s << " rad/s, " << imu.accel_rms_m_s2 << " m/s^2; corner noise "
            << result.pixel_sigma_px() << " px; frames used " << result.frames_used() << ", dropped "
            << result.frames_dropped() << "; outliers removed " << result.outliers_removed() << std::endl;
  if (result.has_validation()) {  // ekf-pem (Hol 2010 Sec. 5): N(0, 1) and white for a correct model
    const ValidationStatistics v = result.validation();
    std::cout << "validation (" << v.frames << " frames, " << v.count << " normalised innovations): mean " << v.mean
              << ", variance " << v.variance << ", Ljung-Box Q(" << v.ljung_box_lags << ") " << v.ljung_box_q
              << " (p " << v.ljung_box_p << ")";
    if (result.has_validation(VIC_VALIDATION_INITIAL_GUESS)) {
      std::cout << "; variance at the initial guess " << result.validation(VIC_VALIDATION_INITIAL_GUESS).variance;
    }
    std::cout << std::endl;
  }
}

// The observability report on stderr (--verbose).
void print_observability(const ResultHandle& result) {
  for (const GroupReport& g : result.observability()) {
    std::cerr << "  " << std::left << std::setw(26) << g.name << std::right;
    if (!g.estimated) {
      std::cerr << "fixed\n";
      continue;
    }
    std::cerr << (g.observable ? "observable" : "NOT observable") << ", worst 1-sigma " << g.worst_sigma
              << " (limit " << g.threshold << ")";
    if (!g.missing_motion.empty()) std::cerr << ": " << g.missing_motion;
    std::cerr << "\n";
  }
}

// A --gate argument NAME=VALUE, checked against the library's gates before anything runs.
struct GateArgument {
  std::string name;
  double limit = 0.0;
};

GateArgument parse_gate(const std::string& text) {
  const std::string::size_type equals = text.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size()) {
    throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "--gate '" + text + "': expected NAME=VALUE");
  }
  GateArgument gate;
  gate.name = text.substr(0, equals);
  const std::string value = text.substr(equals + 1);
  char* end = nullptr;
  gate.limit = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0') {
    throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "--gate '" + text + "': '" + value + "' is not a number");
  }
  try {
    validate_gate(gate.name, gate.limit);
  } catch (const StatusError& e) {
    throw StatusError(e.status(), "--gate '" + text + "': " + e.what());
  }
  return gate;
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
    app.add_flag("--redetect", redetect_,
                 "Detect the target in the images even where mav0/camN/corners.csv exists (in memory: the "
                 "dataset is not modified). Without it corners.csv wins; a camera without one is detected");
    app.add_option("--fix", fixed_groups_,
                   "Hold a parameter group fixed at its initial value (repeatable): one of " + join(parameter_group_names()));
    app.add_option("--estimate", extra_groups_,
                   "Estimate a parameter group beyond the IMU model's (repeatable; --fix wins): one of " +
                       join(parameter_group_names()));
    app.add_option("--robust-loss", robust_loss_, "Robust loss on the corner residuals (batch-ml)")
        ->check(CLI::IsMember({robust_loss_name(VIC_ROBUST_LOSS_NONE), robust_loss_name(VIC_ROBUST_LOSS_HUBER),
                               robust_loss_name(VIC_ROBUST_LOSS_CAUCHY)}))
        ->capture_default_str();
    robust_threshold_option_ = app.add_option("--robust-threshold", robust_threshold_sigmas_,
                                              "The robust loss's threshold in sigmas (default 3)")
                                   ->check(CLI::PositiveNumber);
    imu_noise_scale_option_ = app.add_option("--imu-noise-scale", imu_noise_scale_,
                                             "Factor on imu.yaml's white-noise densities (default 1)")
                                  ->check(CLI::PositiveNumber);
    bias_walk_scale_option_ = app.add_option("--bias-walk-scale", bias_walk_scale_,
                                             "Factor on imu.yaml's random-walk densities (default 1)")
                                  ->check(CLI::PositiveNumber);
    pixel_sigma_option_ =
        app.add_option("--pixel-sigma", pixel_sigma_px_, "Corner noise in px per axis (default: estimated)");
    app.add_option("--gate", gates_,
                   "Quality gate NAME=VALUE (repeatable; exit 3 when one fails): NAME one of " + join(gate_names()));
    app.add_option("--kalibr-out", kalibr_out_,
                   "Write Kalibr's camchain-imucam.yaml, imu.yaml and results-imucam.txt into DIR");
  }

  int run() override {
    CalibratorHandle calibrator = CalibratorHandle::create(backend_from_name(backend_));
    calibrator.set_imu_model(imu_model_from_name(imu_model_));
    calibrator.set_estimate_timeshift(!no_timeshift_);
    if (max_iterations_ > 0) calibrator.set_max_iterations(max_iterations_);
    calibrator.set_verbose(verbose_);
    for (const std::string& group : fixed_groups_) calibrator.fix_group(group);
    for (const std::string& group : extra_groups_) calibrator.estimate_group(group);
    calibrator.set_robust_loss(robust_loss_from_name(robust_loss_));
    if (robust_threshold_option_->count() > 0) calibrator.set_robust_threshold_sigmas(robust_threshold_sigmas_);
    if (imu_noise_scale_option_->count() > 0) calibrator.set_imu_noise_scale(imu_noise_scale_);
    if (bias_walk_scale_option_->count() > 0) calibrator.set_bias_walk_scale(bias_walk_scale_);
    if (pixel_sigma_option_->count() > 0) calibrator.set_pixel_sigma_px(pixel_sigma_px_);
    // results-imucam.txt's corner lines are Kalibr's norm statistics, from the per-corner residuals.
    if (!kalibr_out_.empty()) calibrator.set_keep_residual_details(true);
    std::vector<GateArgument> gates;
    for (const std::string& text : gates_) gates.push_back(parse_gate(text));

    std::cerr << "loading " << dataset_ << std::endl;
    const DatasetHandle dataset = DatasetHandle::load(dataset_, files_);
    for (size_t camera = 0; camera < dataset.camera_count(); ++camera) {
      if (!redetect_ && (dataset.frame_count(camera) > 0 || vic_dataset_image_count(dataset.get(), camera) == 0)) {
        continue;  // corners.csv wins (conventions "Dataset folder"), or there is nothing to detect
      }
      std::cerr << "detecting the target in " << dataset.camera(camera).name << "'s images" << std::endl;
      size_t counts[VIC_DETECT_NUM_COUNTS] = {};
      detect_camera_images(dataset, camera, true, 0, nullptr, verbose_, counts);
      std::cerr << counts[VIC_DETECT_FRAMES] << " of " << counts[VIC_DETECT_IMAGES] << " images with the target, "
                << counts[VIC_DETECT_CORNERS] << " corners" << std::endl;
    }
    std::cerr << "calibrating with " << backend_ << " (" << imu_model_ << ")" << std::endl;
    ResultHandle result = calibrator.run(dataset);
    if (verbose_) print_observability(result);
    std::vector<std::string> failed_gates;
    for (const GateArgument& gate : gates) {
      const GateOutcome outcome = result.check_gate(gate.name, gate.limit);
      if (!outcome.passed) {
        std::ostringstream message;
        message << "quality gate " << gate.name << " failed: " << outcome.actual
                << (gate.name.compare(0, 4, "min_") == 0 || gate.name == "require_converged" ? " < " : " > ")
                << gate.limit;
        failed_gates.push_back(message.str());
      }
    }

    if (!out_.empty()) {
      if (ends_with(out_, ".yaml") || ends_with(out_, ".yml")) {
        result.write_yaml(out_);
      } else {
        result.write_json(out_);
      }
      std::cerr << "wrote " << out_ << std::endl;
    }
    if (!kalibr_out_.empty()) {
      result.write_kalibr(dataset, kalibr_out_);
      std::cerr << "wrote " << kalibr_out_ << "/{camchain-imucam.yaml,imu.yaml,results-imucam.txt}" << std::endl;
    }
    if (json_) {
      std::cout << result.json() << std::endl;
    } else {
      print_summary(result);
    }
    for (const std::string& message : failed_gates) std::cerr << "vic: " << message << std::endl;
    return failed_gates.empty() ? kExitOk : kExitQualityGate;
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
  bool redetect_ = false;
  std::vector<std::string> fixed_groups_;
  std::vector<std::string> extra_groups_;
  std::string robust_loss_ = "none";
  double robust_threshold_sigmas_ = 0.0;
  CLI::Option* robust_threshold_option_ = nullptr;
  double imu_noise_scale_ = 1.0;
  CLI::Option* imu_noise_scale_option_ = nullptr;
  double bias_walk_scale_ = 1.0;
  CLI::Option* bias_walk_scale_option_ = nullptr;
  double pixel_sigma_px_ = 0.0;
  CLI::Option* pixel_sigma_option_ = nullptr;
  std::vector<std::string> gates_;
  std::string kalibr_out_;
};

const Registrar registrar("calibrate", "Calibrate camera-IMU extrinsics, time shift and IMU intrinsics",
                          [] { return std::make_unique<CalibrateCommand>(); });

}  // namespace
}  // namespace vic::cli
