#include "diagnose/effect_test.hpp"

#include <algorithm>

#include "diagnose/distributions.hpp"

namespace vic {

void rank_and_correct(std::vector<EffectTest>* tests, double alpha) {
  std::vector<double> p(tests->size());
  for (size_t i = 0; i < tests->size(); ++i) p[i] = (*tests)[i].p_value;
  const std::vector<double> adjusted = holm_adjusted_p_values(p);
  for (size_t i = 0; i < tests->size(); ++i) {
    (*tests)[i].p_adjusted = adjusted[i];
    (*tests)[i].significant = adjusted[i] <= alpha;
  }
  std::stable_sort(tests->begin(), tests->end(), [](const EffectTest& a, const EffectTest& b) {
    if (a.log_p_value != b.log_p_value) return a.log_p_value < b.log_p_value;
    const double ra = a.statistic / std::max(a.dof, 1), rb = b.statistic / std::max(b.dof, 1);
    if (ra != rb) return ra > rb;
    return static_cast<int>(a.effect) < static_cast<int>(b.effect);
  });
}

}  // namespace vic
