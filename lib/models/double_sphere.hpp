// Double sphere camera (Usenko, Demmel & Cremers 2018; Kalibr's "ds").
//
//   params = [xi alpha fu fv cu cv]
//   d1 = |p|,  zeta = xi d1 + Z,  d2 = sqrt(X^2 + Y^2 + zeta^2),  den = alpha d2 + (1 - alpha) zeta
//   uv = (fu X / den + cu, fv Y / den + cv)                                     (Usenko 2018 eq. 40-41)
//
// Domain (Usenko 2018 eq. 43): Z > -w2 d1 with w1 = alpha / (1 - alpha) if alpha <= 1/2 else
// (1 - alpha) / alpha, and w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1). Parameters: xi in (-1, 1],
// alpha in [0, 1], fu, fv > 0.
//   unproject (eq. 45-47): m = ((u - cu) / fu, (v - cv) / fv), r2 = |m|^2, valid when alpha <= 1/2 or
//   r2 <= 1 / (2 alpha - 1); mz = (1 - alpha^2 r2) / (alpha sqrt(1 - (2 alpha - 1) r2) + 1 - alpha);
//   bearing = (mz xi + sqrt(mz^2 + (1 - xi^2) r2)) / (mz^2 + r2) (m.x, m.y, mz) - (0, 0, xi).
#pragma once

#include "models/camera.hpp"

namespace vic {

class DoubleSphereCamera final : public CameraModel {
 public:
  DoubleSphereCamera(const Eigen::VectorXd& params, int width, int height);

  vic_camera_model type() const override { return VIC_CAMERA_DS; }
  const char* camera_model_name() const override { return "ds"; }
  const char* distortion_model_name() const override { return "none"; }
  int num_intrinsics() const override { return 6; }

  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
               Matrix2Xd* d_uv_d_params = nullptr) const override;
  bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const override;
  std::unique_ptr<CameraModel> clone() const override { return std::make_unique<DoubleSphereCamera>(*this); }

 protected:
  void validate(const Eigen::VectorXd& params) const override;
  void params_changed() override;

 private:
  double w2_ = 0.0;  // the domain's bound Z > -w2 |p|
};

}  // namespace vic
