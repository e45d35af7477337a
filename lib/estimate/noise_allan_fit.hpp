// The four-term noise model of a rate sensor on the Allan variance, and its weighted least-squares
// fit (IEEE Std 952-1997, Annex C: the sum of its independent terms, without quantisation and
// exponentially correlated noise):
//   avar(tau) = N^2 / tau + K^2 tau / 3 + (2 ln 2 / pi) B^2 + R^2 tau^2 / 2
// N white noise density (angle/velocity random walk; Kalibr's *_noise_density), K bias random walk
// (rate random walk; Kalibr's *_random_walk), B bias instability (flicker floor coefficient; the
// Allan deviation's flat floor is B sqrt(2 ln 2 / pi) = 0.664 B), R rate ramp.
#pragma once

#include <vector>

#include "estimate/allan.hpp"

namespace vic {

struct AllanNoiseModel {
  double N = 0.0;  // [u / sqrt(Hz)], u the sensor's unit (rad/s or m/s^2)
  double K = 0.0;  // [u / s / sqrt(Hz)]
  double B = 0.0;  // [u]
  double R = 0.0;  // [u / s]

  double avar(double tau) const;
  // The white + random-walk part alone (the model the calibration uses).
  double avar_white_walk(double tau) const { return N * N / tau + K * K * tau / 3.0; }
};

// Fits (N^2, K^2, B^2, R^2) >= 0 to the overlapping Allan variances avar[i] at tau[i] by weighted
// least squares with the weights 1 / Var[avar^_i] = edf_i / (2 avar_model(tau_i)^2): the
// chi-square variance of each estimate (its correlation across tau is not modelled). The weights
// depend on the model, so the fit is iterated (iteratively reweighted least squares), starting from
// the measured avar and white-noise edf; edf_i comes from `edf_terms[i]` with the fit's own white
// and random-walk strengths (r = N^2 / tau0, q = K^2 tau0). Each step solves the non-negative
// least-squares problem exactly, by trying every support set of the four coefficients.
AllanNoiseModel fit_allan_noise_model(const std::vector<double>& tau, const std::vector<double>& avar,
                                      const std::vector<AllanEdfTerms>& edf_terms, double tau0);

}  // namespace vic
