#include "estimate/noise_local_level.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vic {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;
// Steady state reached when |P - P_steady| <= 1e-13 P_steady + 1e-15: rounding moves the floating
// point fixed point of the recursion by ~eps / (1 - slope) ~ eps / (2 P_steady) relative.
constexpr double kSteadyRelative = 1e-13;
constexpr double kSteadyAbsolute = 1e-15;
constexpr double kStep = 0.05;              // central-difference step in u = log lambda
constexpr double kHalfChi2_95 = 1.9207294103470297;  // chi2_1(0.95) / 2

// The filter in units of r (r = 1): for each lambda = q / r, S1 = sum_{k>=1} e_k^2 / F_k and
// S2 = sum_{k>=1} log F_k, e_k the innovation of y_k and F_k its variance over r. Diffuse start:
// the level after y_0 is y_0 with variance 1 (Durbin & Koopman 2012, ch. 2).
template <int Count>
void filter_sums(const double* y, size_t n, const double* lambda, double* S1, double* S2) {
  double x[Count], P[Count], P_steady[Count], s1[Count], s2[Count];
  for (int f = 0; f < Count; ++f) {
    x[f] = y[0];
    P[f] = 1.0;
    // Steady state of P = (P + lambda) / (P + lambda + 1): P^2 + lambda P - lambda = 0.
    const double l = lambda[f];
    P_steady[f] = l > 0.0 ? 2.0 * l / (l + std::sqrt(l * l + 4.0 * l)) : 0.0;
    s1[f] = 0.0;
    s2[f] = 0.0;
  }
  size_t k = 1;
  for (; k < n; ++k) {
    bool steady = true;
    for (int f = 0; f < Count; ++f) {
      const double P_pred = P[f] + lambda[f];
      const double F_inv = 1.0 / (1.0 + P_pred);
      const double e = y[k] - x[f];
      const double gain = P_pred * F_inv;
      x[f] += gain * e;
      P[f] = gain;  // P_pred r / F with r = 1
      s1[f] += e * e * F_inv;
      s2[f] += std::log1p(P_pred);
      steady = steady &&
               std::abs(P[f] - P_steady[f]) <= kSteadyRelative * P_steady[f] + kSteadyAbsolute;
    }
    if (steady) {
      ++k;
      break;
    }
  }
  double gain[Count], keep[Count], acc[Count];
  for (int f = 0; f < Count; ++f) {
    const double P_pred = P[f] + lambda[f];
    gain[f] = P_pred / (1.0 + P_pred);
    keep[f] = 1.0 - gain[f];
    acc[f] = 0.0;
  }
  const size_t steady_steps = n - std::min(k, n);
  for (; k < n; ++k) {
    const double yk = y[k];
    for (int f = 0; f < Count; ++f) {
      const double e = yk - x[f];
      acc[f] += e * e;
      x[f] = keep[f] * x[f] + gain[f] * yk;
    }
  }
  for (int f = 0; f < Count; ++f) {
    const double P_pred = P[f] + lambda[f];
    S1[f] = s1[f] + acc[f] / (1.0 + P_pred);
    S2[f] = s2[f] + static_cast<double>(steady_steps) * std::log1p(P_pred);
  }
}

double profile_log_likelihood(double S1, double S2, double innovations) {
  return -0.5 * (innovations * (std::log(S1 / innovations) + 1.0 + kLog2Pi) + S2);
}

// The profile log-likelihood and its sums at u - h, u, u + h.
struct Triple {
  double u = 0.0;
  double S1[3] = {0.0, 0.0, 0.0};
  double S2[3] = {0.0, 0.0, 0.0};
  double l[3] = {0.0, 0.0, 0.0};
  double gradient() const { return (l[2] - l[0]) / (2.0 * kStep); }
  double curvature() const { return (l[2] - 2.0 * l[1] + l[0]) / (kStep * kStep); }
};

Triple evaluate(const double* y, size_t n, double u) {
  Triple t;
  t.u = u;
  const double lambda[3] = {std::exp(u - kStep), std::exp(u), std::exp(u + kStep)};
  filter_sums<3>(y, n, lambda, t.S1, t.S2);
  const double innovations = static_cast<double>(n - 1);
  for (int i = 0; i < 3; ++i) t.l[i] = profile_log_likelihood(t.S1[i], t.S2[i], innovations);
  return t;
}

double profile_at(const double* y, size_t n, double u) {
  const double lambda = std::exp(u);
  double S1 = 0.0, S2 = 0.0;
  filter_sums<1>(y, n, &lambda, &S1, &S2);
  return profile_log_likelihood(S1, S2, static_cast<double>(n - 1));
}

}  // namespace

double local_level_log_likelihood(const double* y, size_t n, double r, double q) {
  const double lambda = q / r;
  double S1 = 0.0, S2 = 0.0;
  filter_sums<1>(y, n, &lambda, &S1, &S2);
  const double innovations = static_cast<double>(n - 1);
  return -0.5 * (innovations * (kLog2Pi + std::log(r)) + S2 + S1 / r);
}

LocalLevelFit fit_local_level(const double* y, size_t n, double lambda_start) {
  const double innovations = static_cast<double>(n - 1);
  const double nd = static_cast<double>(n);
  // Below lambda ~ 1 / n^2 the random walk over the whole record is far below the white noise of
  // its mean and the likelihood is flat; above 1e4 the white noise is unidentifiable.
  const double u_low = std::log(1e-4 / (nd * nd)) + kStep;
  const double u_high = std::log(1e4) - kStep;

  LocalLevelFit fit;
  double u = std::clamp(std::log(lambda_start), u_low, u_high);
  Triple current = evaluate(y, n, u);
  bool at_low_bound = false, converged = false;
  for (int iteration = 0; iteration < 60; ++iteration) {
    fit.iterations = iteration + 1;
    const double g = current.gradient();
    const double H = current.curvature();
    double step = H < 0.0 ? -g / H : (g > 0.0 ? 2.0 : -2.0);
    step = std::clamp(step, -2.0, 2.0);
    step = std::clamp(u + step, u_low, u_high) - u;
    at_low_bound = u <= u_low && g <= 0.0;
    if (at_low_bound) break;
    // A Newton step below 1e-4 moves K by 0.005 %: converged.
    if (std::abs(step) < 1e-4) {
      converged = H < 0.0 && u < u_high;
      break;
    }
    // Backtrack until the profile likelihood does not decrease.
    Triple next;
    bool accepted = false;
    for (int halving = 0; halving < 30 && std::abs(step) >= 1e-6; ++halving, step *= 0.5) {
      next = evaluate(y, n, u + step);
      if (next.l[1] >= current.l[1]) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Near the maximum the predicted gain g^2 / (2 |H|) falls below the rounding of l (~1e-7
      // on millions of samples): converged when the Newton step is small.
      converged = H < 0.0 && std::abs(g / H) < 1e-2 && u < u_high;
      break;
    }
    current = next;
    u = current.u;
  }

  if (at_low_bound) {
    fit.converged = true;
    // The supremum is approached as q -> 0: bound q from above by the profile likelihood.
    fit.q_resolved = false;
    fit.r = current.S1[1] / innovations;
    fit.q = 0.0;
    fit.log_likelihood = current.l[1];
    // With lambda on its bound, log r alone is free: its information is n' / 2.
    fit.covariance_log(0, 0) = 2.0 / innovations;
    const double target = current.l[1] - kHalfChi2_95;
    double lo = u_low, hi = u_high;
    if (profile_at(y, n, hi) > target) {
      lo = hi;  // never drops that far inside the searched range: report its end
    } else {
      while (hi - lo > 1e-3) {
        const double mid = 0.5 * (lo + hi);
        (profile_at(y, n, mid) > target ? lo : hi) = mid;
      }
    }
    const double lambda_up = std::exp(lo);
    double S1 = 0.0, S2 = 0.0;
    filter_sums<1>(y, n, &lambda_up, &S1, &S2);
    fit.q_upper95 = lambda_up * S1 / innovations;
    return fit;
  }

  const double S1 = current.S1[1];
  const double dS1 = (current.S1[2] - current.S1[0]) / (2.0 * kStep);
  const double d2S1 = (current.S1[2] - 2.0 * current.S1[1] + current.S1[0]) / (kStep * kStep);
  const double d2S2 = (current.S2[2] - 2.0 * current.S2[1] + current.S2[0]) / (kStep * kStep);
  fit.r = S1 / innovations;
  fit.q = std::exp(u) * fit.r;
  fit.log_likelihood = current.l[1];
  // Hessian of l(s, u) = -1/2 [n' s + S2(u) + S1(u) exp(-s)], s = log r, at s = log(S1 / n').
  Eigen::Matrix2d H;
  H(0, 0) = -0.5 * innovations;
  H(0, 1) = H(1, 0) = 0.5 * innovations * dS1 / S1;
  H(1, 1) = -0.5 * (d2S2 + innovations * d2S1 / S1);
  const Eigen::Matrix2d information = -H;
  // At a maximum l_c'' < 0; -l_c'' is the Schur complement of the information, so it is positive
  // definite (the determinant check guards the finite differences).
  fit.converged = converged && information.determinant() > 0.0;
  if (!fit.converged) return fit;
  Eigen::Matrix2d J;  // (log r, log q) = (s, s + u)
  J << 1.0, 0.0, 1.0, 1.0;
  fit.covariance_log = J * information.inverse() * J.transpose();
  return fit;
}

}  // namespace vic
