// Maximum-likelihood white noise and bias random walk of one IMU axis from its raw static samples.
//
// The model (Nikolic 2016 eqs. 8-9 with the correlation time tau = infinity, sampled as the
// conventions say) is the local-level model of Durbin & Koopman (Time Series Analysis by State
// Space Methods, 2nd ed., 2012, ch. 2):
//   y_k = b_k + v_k,  v_k ~ N(0, r),   r = N^2 * rate      (white noise, density N)
//   b_{k+1} = b_k + w_k,  w_k ~ N(0, q),  q = K^2 / rate    (bias random walk, strength K)
// with a diffuse (unknown, unbounded) initial level, which absorbs the sensor's constant bias and,
// on an accelerometer, gravity. Its exact Gaussian log-likelihood comes from a scalar Kalman filter
// initialised on the first sample, O(n) per evaluation; it equals the likelihood of the differenced
// samples y_{k+1} - y_k = w_k + v_{k+1} - v_k.
// Estimation: with lambda = q / r the filter's innovations e_k and their variances r F_k do not
// depend on r, so r is profiled out (r^ = S1 / n', S1 = sum e_k^2 / F_k, n' = n - 1) and the
// profile log-likelihood
//   l_c(u) = -1/2 [n' log(S1 / n') + S2 + n' (1 + log 2 pi)],  S2 = sum log F_k,  u = log lambda
// is maximised by Newton's method on u, its derivatives from central differences of S1 and S2 at
// u +- h (three filters run in lockstep). Once the filters' variances have converged to their
// steady state the rest of the pass runs with the constant steady-state gains.
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace vic {

struct LocalLevelFit {
  double r = 0.0;                 // white-noise variance per sample
  double q = 0.0;                 // random-walk increment variance per sample (0 when unresolved)
  double log_likelihood = 0.0;    // exact diffuse log-likelihood at (r, q)
  // Covariance of (log r, log q) from the observed information (the Hessian of the
  // log-likelihood in (log r, log lambda), mapped to (log r, log q)). When q is not resolved only
  // its (0, 0) entry is set, 2 / (n - 1).
  Eigen::Matrix2d covariance_log = Eigen::Matrix2d::Zero();
  // False when the likelihood keeps rising as q -> 0: the record cannot tell the random walk from
  // zero. Then q = 0 and q_upper95 is the upper end of the 95 % profile-likelihood interval
  // (l_c dropping by chi2_1(0.95) / 2 = 1.92 from its supremum).
  bool q_resolved = true;
  double q_upper95 = 0.0;
  int iterations = 0;
  // False when Newton's method found no interior maximum in lambda in [1e-4 / n^2, 1e4] (e.g. the
  // random walk swamps the white noise at the sampling rate); the other fields are then not valid.
  bool converged = false;
};

// The exact diffuse log-likelihood of y[0..n) (n >= 2) under white variance r > 0 and random-walk
// variance q >= 0 per sample.
double local_level_log_likelihood(const double* y, size_t n, double r, double q);

// Maximum likelihood over (r, q). lambda_start (> 0) is the starting q / r, e.g. from the Allan
// fit. n >= 3; y must not be constant.
LocalLevelFit fit_local_level(const double* y, size_t n, double lambda_start);

}  // namespace vic
