// Tail probabilities of the reference distributions the diagnosis tests against, and the
// Holm-Bonferroni step-down procedure that controls the family-wise error rate over the vocabulary.
#pragma once

#include <vector>

namespace vic {

// P(X > x) for X ~ chi-square with dof > 0 degrees of freedom (1 for x <= 0).
double chi_square_sf(double x, double dof);
// ln P(X > x), finite where P(X > x) underflows (then from the leading term of the asymptotic
// expansion Gamma(a, y) ~ y^(a-1) e^-y, a = dof / 2, y = x / 2), so that tests whose p-values are
// all 0 in double precision still rank by evidence.
double chi_square_log_sf(double x, double dof);
// P(X >= k) for X ~ Poisson(lambda), lambda > 0, k >= 0.
double poisson_sf(long k, double lambda);

// Holm 1979: with the m p-values sorted increasingly p_(1) <= ... <= p_(m), H_(i) is rejected when
// p_(j) <= alpha / (m - j + 1) for every j <= i. Returns, per input p-value, the Holm-adjusted
// p-value min(1, max_{j <= i} (m - j + 1) p_(j)); a hypothesis is rejected at level alpha exactly
// when its adjusted p-value is <= alpha.
std::vector<double> holm_adjusted_p_values(const std::vector<double>& p_values);

}  // namespace vic
