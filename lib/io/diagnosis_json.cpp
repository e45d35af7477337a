#include "io/diagnosis_json.hpp"

#include "io/result_json.hpp"
#include "vic/vic_version.h"

namespace vic {
namespace {

using nlohmann::json;

json values_json(const Eigen::VectorXd& v) {
  if (v.size() == 0) return nullptr;
  if (v.size() == 1) return v(0);
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

json vector3_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json effects_json(const std::vector<EffectTest>& tests) {
  json a = json::array();
  for (const EffectTest& t : tests) {
    a.push_back({{"name", effect_name(t.effect)},
                 {"method", t.method},
                 {"statistic", t.statistic},
                 {"dof", t.dof},
                 {"p_value", t.p_value},
                 {"log_p_value", t.log_p_value},
                 {"p_adjusted", t.p_adjusted},
                 {"significant", t.significant},
                 {"estimate", values_json(t.estimate)},
                 {"sigma", values_json(t.sigma)}});
  }
  return a;
}

json simulation_json(const SimulationComparison& c) {
  json stats = json::array();
  for (const StatisticComparison& s : c.statistics) {
    stats.push_back({{"name", s.name},
                     {"measured", s.measured},
                     {"simulated_mean", s.simulated_mean},
                     {"simulated_sigma", s.simulated_sigma},
                     {"z", s.z},
                     {"p_value", s.p_value},
                     {"p_adjusted", s.p_adjusted},
                     {"significant", s.significant}});
  }
  json region_du = json::array(), region_dv = json::array(), region_n = json::array();
  for (int i = 0; i < 3; ++i) {
    region_du.push_back(vector3_json(c.measured.region_mean_du.row(i).transpose()));
    region_dv.push_back(vector3_json(c.measured.region_mean_dv.row(i).transpose()));
    region_n.push_back({c.measured.region_corners(i, 0), c.measured.region_corners(i, 1), c.measured.region_corners(i, 2)});
  }
  // The band powers per axis and band (residual_spectra.hpp), measured and the replicas' mean.
  json spectra_measured = json::array(), spectra_simulated = json::array();
  for (int a = 0; a < kSpectrumAxes; ++a) {
    json m = json::array(), s = json::array();
    for (int b = 0; b < kSpectrumBands; ++b) {
      double mean = 0.0;
      for (const ResidualStatistics& r : c.simulated) mean += r.band_power[a][b];
      m.push_back(c.measured.band_power[a][b]);
      s.push_back(c.simulated.empty() ? 0.0 : mean / static_cast<double>(c.simulated.size()));
    }
    spectra_measured.push_back(m);
    spectra_simulated.push_back(s);
  }
  json axes = json::array(), bands = json::array(), edges = json::array();
  for (const char* a : kSpectrumAxisNames) axes.push_back(a);
  for (const char* b : kSpectrumBandNames) bands.push_back(b);
  for (double e : kSpectrumBandEdges) edges.push_back(e);
  return {{"method", c.method},
          {"replicas", c.replicas},
          {"spectra",
           {{"axes", axes},
            {"bands", bands},
            {"band_edges_nyquist", edges},
            {"measured", spectra_measured},
            {"simulated_mean", spectra_simulated}}},
          {"family_alpha", c.family_alpha},
          {"consistent", c.consistent},
          {"statistics", stats},
          {"measured_region_mean_du", region_du},
          {"measured_region_mean_dv", region_dv},
          {"measured_region_corners", region_n}};
}

}  // namespace

json diagnosis_to_json(const Diagnosis& d) {
  json causes = json::array();
  for (Effect e : d.causes) causes.push_back(effect_name(e));
  json steps = json::array();
  for (const SelectionStep& s : d.steps) {
    steps.push_back({{"model", s.model},
                     {"added", s.added ? json(effect_name(*s.added)) : json(nullptr)},
                     {"effects", effects_json(s.tests)}});
  }
  const ModelGain& g = d.gain;
  return {{"vic_version", std::to_string(VIC_VERSION_MAJOR) + "." + std::to_string(VIC_VERSION_MINOR) + "." +
                              std::to_string(VIC_VERSION_PATCH)},
          {"base_model", d.base_model},
          {"consistent", d.consistent},
          {"effects", effects_json(d.effects)},
          {"cause", d.causes.empty() ? json(nullptr) : json(effect_name(d.causes.front()))},
          {"causes", causes},
          {"extended_model", d.extended_model},
          {"gain",
           {{"validation_cost_base", g.validation_cost_base},
            {"validation_cost_extended", g.validation_cost_extended},
            {"validation_rms_px_base", g.validation_rms_px_base},
            {"validation_rms_px_extended", g.validation_rms_px_extended},
            {"visual_variance_base", g.visual_variance_base},
            {"visual_variance_extended", g.visual_variance_extended},
            {"inertial_variance_base", g.inertial_variance_base},
            {"inertial_variance_extended", g.inertial_variance_extended},
            {"validation_frames", g.validation_frames},
            {"validation_neg2_log_likelihood_base", g.validation_neg2_log_likelihood_base},
            {"validation_neg2_log_likelihood_extended", g.validation_neg2_log_likelihood_extended},
            {"rotation_change_rad", vector3_json(g.rotation_change_rad)},
            {"translation_change_m", vector3_json(g.translation_change_m)},
            {"sigma_rotation_rad", vector3_json(g.sigma_rotation_rad)},
            {"sigma_translation_m", vector3_json(g.sigma_translation_m)}}},
          {"family_alpha", d.family_alpha},
          {"pixel_sigma_px", d.pixel_sigma_px},
          {"estimation_frames", d.estimation_frames},
          {"runtime_s", d.runtime_s},
          {"steps", steps},
          {"simulation_comparison", d.simulation_comparison.replicas > 0 ? simulation_json(d.simulation_comparison)
                                                                          : json(nullptr)},
          {"base_fit", result_to_json(d.base_fit)},
          {"extended_fit", result_to_json(d.extended_fit)}};
}

}  // namespace vic
