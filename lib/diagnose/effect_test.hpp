// One effect's test against the current model: statistic, degrees of freedom, p-value, the effect's
// estimate with its 1-sigma, and (after the family's correction) its Holm-adjusted p-value.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "diagnose/effects.hpp"

namespace vic {

struct EffectTest {
  Effect effect = Effect::kTimeshift;
  std::string method;         // "score", "likelihood-ratio", "white-noise-level", "outlier-count"
  double statistic = 0.0;     // chi-square distributed with `dof` under the current model
  int dof = 0;
  double p_value = 1.0;
  double log_p_value = 0.0;   // ln p, finite where p underflows (the ranking key)
  double p_adjusted = 1.0;    // Holm-adjusted over the tests of one selection step
  bool significant = false;   // p_adjusted <= the family-wise level
  Eigen::VectorXd estimate;   // the effect's value (units of its group; see effects.hpp)
  Eigen::VectorXd sigma;      // 1-sigma of estimate (empty when not available)
};

// Applies Holm's correction at family-wise level alpha to `tests` (diagnose/distributions.hpp) and
// sorts them by evidence: smallest ln p first, then larger statistic per dof, then vocabulary order.
void rank_and_correct(std::vector<EffectTest>* tests, double alpha);

}  // namespace vic
