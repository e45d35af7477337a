#include "estimate/observability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vic {
namespace {

constexpr double kMinEigenvalue = 1e-300;

const char* group_unit(ParamGroup g) {
  switch (g) {
    case ParamGroup::kExtrinsicRotation: return "rad";
    case ParamGroup::kExtrinsicTranslation: return "m";
    case ParamGroup::kGravityDirection: return "rad";
    case ParamGroup::kTimeshift: return "s";
    case ParamGroup::kGyroGSensitivity: return "rad/s per m/s^2";
    case ParamGroup::kLineDelay: return "s/row";
    default: return "";
  }
}

const char* group_motion(ParamGroup g) {
  switch (g) {
    case ParamGroup::kExtrinsicRotation:
      return "rotate the sensor about at least two axes";
    case ParamGroup::kExtrinsicTranslation:
      return "rotate the sensor about all three axes (the lever arm shows only under rotation)";
    case ParamGroup::kGravityDirection:
      return "turn the sensor to several orientations (only a changing attitude separates the accelerometer "
             "bias from the target's tilt)";
    case ParamGroup::kTimeshift:
      return "rotate the sensor back and forth so that the angular rate varies";
    case ParamGroup::kGyroScale:
    case ParamGroup::kGyroMisalignment:
      return "rotate the sensor about each of its three axes";
    case ParamGroup::kGyroGSensitivity:
      return "rotate the sensor in many orientations so that gravity points along each of its axes";
    case ParamGroup::kAccelScale:
    case ParamGroup::kAccelMisalignment:
      return "turn the sensor so that gravity points along each of its axes, and accelerate along each";
    case ParamGroup::kLineDelay:
      return "rotate the sensor fast (about the camera's x and y axes) while the target fills the image's height";
    case ParamGroup::kCameraIntrinsics:
      return "view the target at several distances and tilts, filling the image up to its corners";
  }
  return "";
}

std::string fmt(double x, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace

std::vector<ParameterGroupReport> observability_report(const Eigen::MatrixXd& S, const std::vector<int>& full_index,
                                                       const ParamLayout& layout) {
  const int P = static_cast<int>(full_index.size());
  std::vector<int> group_of(P);
  Eigen::VectorXd t(P);
  for (int i = 0; i < P; ++i) {
    const int g = static_cast<int>(layout.group_of(full_index[i]));
    group_of[i] = g;
    t(i) = kObservabilityThreshold[g];
  }
  Eigen::MatrixXd cov_scaled = Eigen::MatrixXd::Zero(P, P);
  if (P > 0) {
    const Eigen::MatrixXd S_scaled = t.asDiagonal() * S * t.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S_scaled);
    const Eigen::VectorXd inv = eig.eigenvalues().cwiseMax(kMinEigenvalue).cwiseInverse();
    cov_scaled = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  }

  std::vector<ParameterGroupReport> out(kNumParamGroups);
  for (int g = 0; g < kNumParamGroups; ++g) {
    ParameterGroupReport& r = out[g];
    const ParamGroup group = static_cast<ParamGroup>(g);
    r.name = param_group_name(group);
    r.dimension = layout.dim(group);
    r.threshold = kObservabilityThreshold[g];
    r.sigma = Eigen::VectorXd::Zero(r.dimension);
    r.worst_direction = Eigen::VectorXd::Zero(r.dimension);
    std::vector<int> members;
    for (int i = 0; i < P; ++i) {
      if (group_of[i] == g) members.push_back(i);
    }
    if (members.empty()) continue;
    r.estimated = true;
    const int m = static_cast<int>(members.size());
    Eigen::MatrixXd block(m, m);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) block(a, b) = cov_scaled(members[a], members[b]);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(block);
    const double worst_scaled = std::sqrt(std::max(eig.eigenvalues()(m - 1), 0.0));
    r.worst_sigma = worst_scaled * r.threshold;
    for (int a = 0; a < m; ++a) {
      const int component = full_index[members[a]] - kParamGroupOffset[g];
      r.sigma(component) = std::sqrt(std::max(block(a, a), 0.0)) * r.threshold;
      r.worst_direction(component) = eig.eigenvectors()(a, m - 1);
    }
    // A sign convention for the direction: its largest component positive.
    Eigen::Index big;
    r.worst_direction.cwiseAbs().maxCoeff(&big);
    if (r.worst_direction(big) < 0.0) r.worst_direction = -r.worst_direction;
    r.observable = std::isfinite(r.worst_sigma) && r.worst_sigma <= r.threshold;
    if (!r.observable) r.missing_motion = group_motion(group);
  }
  return out;
}

std::string not_observable_message(ParamGroup g, const ParameterGroupReport& r) {
  std::string dir;
  for (int i = 0; i < r.worst_direction.size(); ++i) dir += (i ? ", " : "") + fmt(r.worst_direction(i), 2);
  const std::string unit = group_unit(g);
  std::string where;
  if (g == ParamGroup::kExtrinsicRotation) where = " (about the IMU-frame axis (" + dir + "))";
  else if (g == ParamGroup::kExtrinsicTranslation) where = " (along the IMU-frame axis (" + dir + "))";
  else if (r.dimension > 1) where = " (direction (" + dir + ") of its components)";
  return r.name + " is not observable" + where + ": 1-sigma " + fmt(r.worst_sigma) + (unit.empty() ? "" : " " + unit) +
         " exceeds the limit " + fmt(r.threshold) + (unit.empty() ? "" : " " + unit) + "; " + r.missing_motion +
         ", or hold the group fixed";
}

}  // namespace vic
