// ekf-pem's validation statistics (estimate/ekf_validation) against independent truth: the
// Ljung-Box p-value against the chi-square quantile, white and correlated sequences, and the
// result JSON's "validation" object read back exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "estimate/allan.hpp"
#include "estimate/ekf_validation.hpp"
#include "io/result_json.hpp"

namespace vic {
namespace {

std::vector<double> white(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<double> v(n);
  for (double& x : v) x = normal(rng);
  return v;
}

TEST(EkfValidation, LjungBoxPValueIsTheChiSquareTail) {
  // Q at the chi-square(m) quantile q_p has p-value 1 - p (the quantile is allan.hpp's Newton on
  // Eigen's igamma; the p-value Eigen's igammac).
  std::vector<double> v = white(5000, 1);
  const InnovationStatistics s = innovation_statistics(v.data(), static_cast<int>(v.size()));
  EXPECT_EQ(s.whiteness_lags, kWhitenessLags);
  EXPECT_NEAR(chi_square_quantile(1.0 - s.whiteness_p, s.whiteness_lags), s.whiteness_q, 1e-6 * s.whiteness_q);
  EXPECT_EQ(s.whiteness_q_critical, chi_square_quantile(0.95, kWhitenessLags));
}

TEST(EkfValidation, WhiteNoisePassesAndCorrelatedNoiseFails) {
  // 20 white sequences: the p-values of a correct test are uniform, so more than 2 below 0.01
  // happens with probability 1.7e-2; AR(1) with coefficient 0.3 over n = 5000 gives Q ~ 500.
  int small = 0;
  for (uint32_t seed = 0; seed < 20; ++seed) {
    const std::vector<double> v = white(5000, 100 + seed);
    const InnovationStatistics s = innovation_statistics(v.data(), 5000);
    EXPECT_GE(s.whiteness_p, 0.0);
    EXPECT_LE(s.whiteness_p, 1.0);
    if (s.whiteness_p < 0.01) ++small;
    EXPECT_NEAR(s.variance, 1.0, 0.1);
  }
  EXPECT_LE(small, 2);
  std::vector<double> ar = white(5000, 7);
  for (size_t i = 1; i < ar.size(); ++i) ar[i] += 0.3 * ar[i - 1];
  const InnovationStatistics s = innovation_statistics(ar.data(), 5000);
  EXPECT_GT(s.whiteness_q, 200.0);
  EXPECT_LT(s.whiteness_p, 1e-10);
}

TEST(EkfValidation, ResultJsonCarriesTheStatisticsAndReadsThemBack) {
  CalibrationResult r;
  r.backend = "ekf-pem";
  const std::vector<double> v = white(3000, 3);
  r.validation_innovations = innovation_statistics(v.data(), 3000);
  r.validation_innovations.frames = 12;
  std::vector<double> wide = v;
  for (double& x : wide) x *= 2.5;
  r.validation_innovations_initial = innovation_statistics(wide.data(), 3000);
  r.validation_innovations_initial.frames = 12;
  const nlohmann::json j = result_to_json(r);
  ASSERT_TRUE(j.contains("validation"));
  const nlohmann::json& jv = j["validation"];
  EXPECT_EQ(jv["frames"], 12);
  EXPECT_EQ(jv["count"], 3000);
  EXPECT_EQ(jv["variance"], r.validation_innovations.variance);
  EXPECT_EQ(jv["ljung_box"]["dof"], kWhitenessLags);
  EXPECT_EQ(jv["ljung_box"]["p_value"], r.validation_innovations.whiteness_p);
  EXPECT_EQ(jv["histogram"]["edges"].size(), static_cast<size_t>(kInnovationBins + 1));
  EXPECT_EQ(jv["histogram"]["counts"].size(), static_cast<size_t>(kInnovationBins));
  EXPECT_EQ(jv["histogram"]["expected_normal"].size(), static_cast<size_t>(kInnovationBins));
  EXPECT_EQ(jv["initial_guess"]["variance"], r.validation_innovations_initial.variance);
  EXPECT_FALSE(jv["initial_guess"].contains("initial_guess"));
  const CalibrationResult back = result_from_json(nlohmann::json::parse(j.dump()), "r.json");
  EXPECT_EQ(result_to_json(back).dump(), j.dump());
  EXPECT_EQ(back.validation_innovations.histogram_counts, r.validation_innovations.histogram_counts);

  // Only ekf-pem results (validation statistics present) have the object.
  CalibrationResult batch;
  EXPECT_FALSE(result_to_json(batch).contains("validation"));
  // A malformed object is bad input naming the key.
  nlohmann::json bad = j;
  bad["validation"]["histogram"]["counts"].push_back(1);
  try {
    result_from_json(bad, "r.json");
    FAIL() << "a histogram with one count too many was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
    EXPECT_NE(std::string(e.what()).find("validation.histogram"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vic
