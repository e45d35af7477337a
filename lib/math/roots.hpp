// Scalar root finding for the camera models' inverses and domain bounds. Header-only, allocation-free,
// deterministic.
#pragma once

#include <cmath>

namespace vic {

// The root of f on [lo, hi], where f(lo) and f(hi) have opposite signs, by Newton's method kept
// inside a shrinking bracket (a bisection step whenever Newton would leave it or converge slowly).
// fdf(x, &f, &df) evaluates f and its derivative; f_lo = f(lo) and f_hi = f(hi) are given by the
// caller. x0 is the first guess (the bracket's middle if outside it). Returns false if the signs do
// not differ or it fails to converge to |dx| <= 4 eps |x| (+ the smallest normal double) in 200 steps.
template <class FDF>
bool bracketed_newton(const FDF& fdf, double lo, double f_lo, double hi, double f_hi, double x0, double* root) {
  double df;
  if (f_lo == 0.0) { *root = lo; return true; }
  if (f_hi == 0.0) { *root = hi; return true; }
  if ((f_lo < 0.0) == (f_hi < 0.0) || !std::isfinite(f_lo) || !std::isfinite(f_hi)) return false;
  // Keep f(x_neg) < 0 < f(x_pos).
  double x_neg = f_lo < 0.0 ? lo : hi;
  double x_pos = f_lo < 0.0 ? hi : lo;
  double x = x0 > lo && x0 < hi ? x0 : 0.5 * (lo + hi);
  double step_before_last = std::fabs(hi - lo);
  double step = step_before_last;
  double f;
  fdf(x, &f, &df);
  constexpr double kEps = 2.220446049250313e-16;
  constexpr double kTiny = 2.2250738585072014e-308;
  for (int iter = 0; iter < 200; ++iter) {
    if (f == 0.0) { *root = x; return true; }
    const bool newton_leaves_bracket = ((x - x_pos) * df - f) * ((x - x_neg) * df - f) > 0.0;
    const bool newton_too_slow = std::fabs(2.0 * f) > std::fabs(step_before_last * df);
    step_before_last = step;
    if (newton_leaves_bracket || newton_too_slow || !std::isfinite(df) || df == 0.0) {
      step = 0.5 * (x_pos - x_neg);
      x = x_neg + step;
    } else {
      step = f / df;
      x -= step;
    }
    if (std::fabs(step) <= 4.0 * kEps * std::fabs(x) + kTiny) { *root = x; return true; }
    fdf(x, &f, &df);
    if (!std::isfinite(f)) return false;
    if (f < 0.0) x_neg = x; else x_pos = x;
  }
  return false;
}

// The same, evaluating f(lo) and f(hi) itself.
template <class FDF>
bool bracketed_newton(const FDF& fdf, double lo, double hi, double x0, double* root) {
  double f_lo, f_hi, df;
  fdf(lo, &f_lo, &df);
  fdf(hi, &f_hi, &df);
  return bracketed_newton(fdf, lo, f_lo, hi, f_hi, x0, root);
}

// The first x in (lo, hi] at which f, positive at lo, becomes <= 0 (located on a grid of `steps`
// cells, then by bisection to full precision); hi if f stays positive on the grid.
template <class F>
double first_nonpositive(const F& f, double lo, double hi, int steps = 1024) {
  const double h = (hi - lo) / steps;
  double a = lo;
  for (int i = 1; i <= steps; ++i) {
    double b = i == steps ? hi : lo + i * h;
    if (!(f(b) > 0.0)) {
      for (int k = 0; k < 200 && b - a > 4.0 * 2.220446049250313e-16 * std::fabs(b); ++k) {
        const double m = 0.5 * (a + b);
        if (f(m) > 0.0) a = m; else b = m;
      }
      return b;
    }
    a = b;
  }
  return hi;
}

}  // namespace vic
