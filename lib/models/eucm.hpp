// Enhanced unified camera model (Khomutenko, Garcia & Martinet 2016; Kalibr's "eucm").
//
//   params = [alpha beta fu fv cu cv]
//   rho = sqrt(beta (X^2 + Y^2) + Z^2),  den = alpha rho + (1 - alpha) Z,
//   uv = (fu X / den + cu, fv Y / den + cv)
//
// Domain: Z > -w rho with w = alpha / (1 - alpha) if alpha <= 1/2 else (1 - alpha) / alpha (the
// unified model's one-to-one region applied to (sqrt(beta) X, sqrt(beta) Y, Z)). Parameters:
// alpha in [0, 1], beta > 0, fu, fv > 0.
//   unproject: m = ((u - cu) / fu, (v - cv) / fv), r2 = |m|^2, valid when alpha <= 1/2 or
//   r2 <= 1 / ((2 alpha - 1) beta); mz = (1 - beta alpha^2 r2) / (alpha sqrt(1 - (2 alpha - 1) beta r2)
//   + 1 - alpha); bearing = (m.x, m.y, mz) normalised, rejected outside the domain.
#pragma once

#include "models/camera.hpp"

namespace vic {

class EucmCamera final : public CameraModel {
 public:
  EucmCamera(const Eigen::VectorXd& params, int width, int height);

  vic_camera_model type() const override { return VIC_CAMERA_EUCM; }
  const char* camera_model_name() const override { return "eucm"; }
  const char* distortion_model_name() const override { return "none"; }
  int num_intrinsics() const override { return 6; }

  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
               Matrix2Xd* d_uv_d_params = nullptr) const override;
  bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const override;
  std::unique_ptr<CameraModel> clone() const override { return std::make_unique<EucmCamera>(*this); }

 protected:
  void validate(const Eigen::VectorXd& params) const override;
  void params_changed() override;

 private:
  double w_ = 0.0;  // the domain's bound Z > -w rho
};

}  // namespace vic
