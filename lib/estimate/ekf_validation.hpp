// Validation of an ekf-pem calibration (Hol 2010 Sec. 5 and Fig. 7): statistics of the normalised
// innovations (eq. 29) on the validation part of the data, which a correct model and correct
// parameters make white N(0, 1).
//  - mean and variance;
//  - whiteness: the Ljung-Box statistic Q = n (n + 2) sum_{k=1..m} rho_k^2 / (n - k) of the sequence
//    in time order (within a frame in the order of the sequential updates, which are uncorrelated
//    for a correct model too), chi-square with m degrees of freedom for white innovations, with its
//    95 % quantile and its p-value P(chi-square(m) > Q);
//  - a histogram on kInnovationBins equal bins over [-kInnovationRange, kInnovationRange] with the
//    counts N(0, 1) gives for the same number of values (Fig. 7's black line).
#pragma once

#include "estimate/result.hpp"

namespace vic {

constexpr int kInnovationBins = 32;
constexpr double kInnovationRange = 4.0;
constexpr int kWhitenessLags = 20;

// values: n >= 2 normalised innovations in time order.
InnovationStatistics innovation_statistics(const double* values, int n);

}  // namespace vic
