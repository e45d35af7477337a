// Scaramuzza's polynomial omnidirectional camera in the form of Hol 2010 eqs. 10-13.
//
//   params = [s_x s_theta s_y x0 y0 a_0 ... a_n]   (n + 1 >= 2 coefficients; camchain: intrinsics
//            s_x s_theta s_y x0 y0, distortion_model "polynomial", distortion_coeffs a_0 ... a_n)
//   lambda (u, v, f(rho)) = (X, Y, Z), lambda > 0,  f(rho) = sum_i a_i rho^i        (eq. 10)
//   (u, v) = (beta / r) (X, Y),  r = sqrt(X^2 + Y^2), beta the root of
//   f(beta) - (Z / r) beta = 0                                                   (eq. 11a, 11b)
//   x = s_x u + s_theta v + x0,  y = s_y v + y0  (pixels, top-left pixel centre at (0, 0))  (eq. 13)
// d(u, v) / dp_C is the closed form of eq. 12 (gamma = Z - r f'(beta), eq. 12b).
//
// Domain. The ray's cot(elevation) Z / r = f(beta) / beta must be a strictly decreasing function of
// beta, so that eq. 11b has one root and eq. 12's gamma > 0; this holds for beta < rho_max with
//   rho_max = min(the first rho > 0 where f(rho) - rho f'(rho) = 0, the largest radius of the image)
// where the image's largest radius is that of its farthest corner (-0.5 or size - 0.5) in analog
// coordinates (so every pixel of the image is covered, and no extrapolation beyond it is trusted).
// project() accepts p_C iff the root beta lies in [0, rho_max) (on the axis: Z > 0), i.e.
// r f(rho_max) - Z rho_max < 0; unproject() accepts pixels whose analog radius is below rho_max.
// Parameters: s_x, s_y > 0 and a_0 > 0 (Z > 0 in front of the lens, f(0) = a_0).
// On the optical axis (r = 0) the a_1 term of eq. 12 has no limit (f has a cone point there unless
// a_1 = 0, as Scaramuzza's calibrations set it); that term is taken as 0 there.
#pragma once

#include "models/camera.hpp"

namespace vic {

class ScaramuzzaCamera final : public CameraModel {
 public:
  // params: 5 + (n + 1) values with n + 1 >= 2.
  ScaramuzzaCamera(const Eigen::VectorXd& params, int width, int height);

  vic_camera_model type() const override { return VIC_CAMERA_SCARAMUZZA; }
  const char* camera_model_name() const override { return "scaramuzza"; }
  const char* distortion_model_name() const override { return "polynomial"; }
  int num_intrinsics() const override { return 5; }

  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
               Matrix2Xd* d_uv_d_params = nullptr) const override;
  bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const override;
  std::unique_ptr<CameraModel> clone() const override { return std::make_unique<ScaramuzzaCamera>(*this); }

  // The domain's bound on the analog radius beta (see above).
  double rho_max() const { return rho_max_; }

 protected:
  void validate(const Eigen::VectorXd& params) const override;
  void params_changed() override;

 private:
  double poly(double rho) const;                         // f(rho), eq. 10b
  double poly_derivative(double rho) const;              // f'(rho)
  Eigen::Vector2d analog_from_pixel(const Eigen::Vector2d& xy) const;  // inverse of eq. 13

  double rho_max_ = 0.0;
  double f_rho_max_ = 0.0;  // f(rho_max_)
};

}  // namespace vic
