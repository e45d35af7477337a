// Observability of the calibration parameters from the information matrix.
//
// S is the marginal information of the estimated parameters (the Schur complement of the frame
// states in the batch normal equations, batch_system.hpp). Each group g has a threshold t_g in its
// units (kObservabilityThreshold): a 1-sigma beyond it means the data do not determine the group.
// With the scaling D = diag(t) the information of y = D^-1 theta is D S D = V L V^T; its covariance
// V L^-1 V^T (eigenvalues below 1e-300 count as 1e-300, so exact rank deficiency is infinite
// variance rather than a failure). Group g's worst 1-sigma is t_g sqrt(max eig of the g-block of that
// covariance): the group is observable if it is at most t_g.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimate/parameter_groups.hpp"
#include "estimate/result.hpp"

namespace vic {

// Per group (parameter_groups.hpp order): rad, m, rad, s, -, -, rad/s per m/s^2, -, -, s/row
// (0.1 ms/row: a 480-row frame's readout known to 48 ms), and for camera_intrinsics 5 (px for the
// focal lengths and the principal point; the unit-less distortion coefficients are checked against
// the same number, a loose check).
constexpr double kObservabilityThreshold[kNumParamGroups] = {0.1, 0.1, 0.1, 0.02, 0.1, 0.1, 0.01, 0.1, 0.1, 1e-4, 5.0};

// S: information of the estimated parameters; full_index[i]: the full-vector index
// (parameter_groups.hpp, layout) of estimated parameter i, increasing. Returns one report per group.
std::vector<ParameterGroupReport> observability_report(const Eigen::MatrixXd& S, const std::vector<int>& full_index,
                                                       const ParamLayout& layout);

// "NAME is not observable (about the IMU-frame axis (x, y, z)): 1-sigma X UNIT exceeds the limit
// Y UNIT; MOTION, or hold the group fixed".
std::string not_observable_message(ParamGroup group, const ParameterGroupReport& report);

}  // namespace vic
