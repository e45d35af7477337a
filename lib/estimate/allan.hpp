// Overlapping Allan variance of a uniformly sampled rate signal, its equivalent degrees of freedom
// and chi-square confidence intervals.
//
// With y_0..y_{n-1} sampled every tau0 and theta_k = sum_{i<k} y_i (theta_0 = 0, k = 0..n), the
// overlapping Allan variance at cluster size m (tau = m tau0) is (IEEE Std 952-1997 Annex C;
// Riley, Handbook of Frequency Stability Analysis, NIST SP 1065, 2008, "overlapping Allan
// variance", written with the sum theta in place of the phase):
//   avar(m) = 1 / (2 m^2 M) sum_{k=0}^{M-1} (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2,  M = n+1-2m
// i.e. half the mean square difference of adjacent m-sample averages, over every start k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vic {

// Cluster sizes m on a logarithmic grid with `per_decade` points per decade (rounded to integers,
// duplicates dropped), from 1 up to the largest m with M = n + 1 - 2m >= 1, i.e. floor(n / 2).
std::vector<int64_t> allan_cluster_sizes(size_t n, int per_decade);

// avar[i] for cluster size m[i] (each 1 <= m[i] <= n / 2) of y[0..n). O(n) per cluster size.
// The mean of y is removed first (it does not change avar; it keeps the running sum small).
// `theta` is a work buffer (resized to n + 1).
void overlapping_allan_variance(const double* y, size_t n, const std::vector<int64_t>& m,
                                std::vector<double>& theta, double* avar);

// Equivalent degrees of freedom of the overlapping estimator at cluster size m over n samples when
// y is white noise of variance r per sample plus a random walk whose per-sample increments have
// variance q (the discrete model of the conventions), r, q >= 0, r + q > 0:
//   edf = 2 E[avar^]^2 / Var[avar^]  (Greenhall & Riley, "Uncertainty of stability variances based
//   on finite differences", Proc. 35th PTTI, 2003), evaluated exactly for this Gaussian model: with
//   D_k = theta_{k+2m} - 2 theta_{k+m} + theta_k stationary with autocovariance R(j) (zero for
//   |j| >= 2m), Var[mean of M squares] = 2 / M^2 sum_{|j|<M} (M - |j|) R(j)^2, so
//   edf = M^2 R(0)^2 / sum_{|j|<M} (M - |j|) R(j)^2.
//   White part:  R(j) = r a_j, a_j = 2m - 3|j| for |j| <= m, |j| - 2m for m <= |j| <= 2m.
//   Random walk: D_k = sum_i w_i c_i with c the triangle box_m * box_m, so R(j) = q b_j,
//   b_j = N4(j + 2m - 2), N4(s) the number of ways to write s as a sum of four integers in [0, m).
// The sums A = sum (M - |j|) a_j^2, B = sum (M - |j|) b_j^2, C = sum (M - |j|) a_j b_j depend on
// (n, m) alone: AllanEdfTerms holds them (O(m) to build), and edf(r, q) is then O(1):
//   edf = M^2 (r a_0 + q b_0)^2 / (r^2 A + 2 r q C + q^2 B).
struct AllanEdfTerms {
  double M = 0.0, a0 = 0.0, b0 = 0.0, A = 0.0, B = 0.0, C = 0.0;
};
AllanEdfTerms allan_edf_terms(size_t n, int64_t m);
double allan_edf(const AllanEdfTerms& terms, double r, double q);

// The p-quantile of the chi-square distribution with `dof` > 0 degrees of freedom (non-integer
// allowed), 0 < p < 1.
double chi_square_quantile(double p, double dof);

// Two-sided confidence interval [low, high] of the level `confidence` (e.g. 0.95) for the true
// Allan variance given the estimate and its edf: avar edf / chi2_{(1 +- confidence) / 2}(edf)
// (Riley, NIST SP 1065, "confidence intervals" from the chi-square distribution).
void allan_variance_interval(double avar, double edf, double confidence, double* low, double* high);

}  // namespace vic
