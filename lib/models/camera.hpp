// Camera projection models. Each maps a point in the camera frame C to a pixel (the top-left
// pixel's centre at (0, 0), u right, v down) and back to a bearing. The parameter vector of each model
// is its intrinsics followed by its distortion coefficients, in the order documented at
// vic_camera_model in include/vic/vic.h; each implementation's header states its equations and the
// domain on which projection is valid.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "vic/vic.h"

namespace vic {

using Matrix23d = Eigen::Matrix<double, 2, 3>;
using Matrix2Xd = Eigen::Matrix<double, 2, Eigen::Dynamic>;

class CameraModel {
 public:
  virtual ~CameraModel() = default;

  virtual vic_camera_model type() const = 0;
  // Kalibr camchain.yaml names: camera_model (pinhole, omni, ds, eucm, scaramuzza) and
  // distortion_model (none, radtan, equidistant, polynomial).
  virtual const char* camera_model_name() const = 0;
  virtual const char* distortion_model_name() const = 0;
  // How many leading entries of params() are camchain "intrinsics" (the rest: "distortion_coeffs").
  virtual int num_intrinsics() const = 0;

  // Projects p_C. Returns false when p_C lies outside the model's valid domain (outputs then
  // unspecified). d_uv_d_pC (2x3) and d_uv_d_params (2 x num_params, resized if needed) are optional.
  virtual bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
                       Matrix2Xd* d_uv_d_params = nullptr) const = 0;
  // The unit bearing in C of pixel uv. Returns false when uv has no valid preimage.
  virtual bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const = 0;

  virtual std::unique_ptr<CameraModel> clone() const = 0;

  const Eigen::VectorXd& params() const { return params_; }
  int num_params() const { return static_cast<int>(params_.size()); }
  // Replaces the parameters (same count); throws vic::Error(VIC_ERROR_BAD_INPUT) if invalid.
  void set_params(const Eigen::VectorXd& params);
  int width() const { return width_; }
  int height() const { return height_; }
  bool in_image(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() <= width_ - 0.5 && uv.y() <= height_ - 0.5;
  }

 protected:
  CameraModel(Eigen::VectorXd params, int width, int height)
      : params_(std::move(params)), width_(width), height_(height) {}
  // Model-specific parameter checks (e.g. positive focal lengths); throw on violation.
  virtual void validate(const Eigen::VectorXd& params) const = 0;
  // Recomputes what a model derives from params_ (e.g. its domain's bound); called after each change.
  virtual void params_changed() {}
  // Checks the image size, finiteness and validate(params_), then calls params_changed(); every
  // model's constructor ends with it. Throws vic::Error(VIC_ERROR_BAD_INPUT).
  void init();

  Eigen::VectorXd params_;
  int width_;
  int height_;
};

// Builds a model from the enum and its full parameter vector; throws vic::Error(VIC_ERROR_BAD_INPUT)
// with a reason (no file prefix) if the count or a value is invalid or width/height <= 0.
std::unique_ptr<CameraModel> make_camera(vic_camera_model type, const std::vector<double>& params,
                                         int width, int height);
// Builds a model from Kalibr camchain names (camera_model, distortion_model) with separate intrinsics
// and distortion vectors; throws vic::Error(VIC_ERROR_BAD_INPUT) naming an unknown model.
std::unique_ptr<CameraModel> make_camera(const std::string& camera_model,
                                         const std::string& distortion_model,
                                         const std::vector<double>& intrinsics,
                                         const std::vector<double>& distortion, int width, int height);

}  // namespace vic
