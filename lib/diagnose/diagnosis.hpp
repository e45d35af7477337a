// `vic diagnose`: what the object of conventions.md "Diagnosis" holds, and the options.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "diagnose/effect_test.hpp"
#include "diagnose/effects.hpp"
#include "diagnose/simulated_comparison.hpp"
#include "estimate/result.hpp"

namespace vic {

struct DiagnosisOptions {
  DiagnosisModel base;               // default: calibrated without time shift (Hol 2010's model)
  double family_alpha = 0.01;        // family-wise error rate of each selection step (Holm)
  double estimation_fraction = 0.7;  // share of the frames' time span fitted; the rest validates
  // Forward selection stops after this many effects; by default the whole vocabulary, i.e. it runs
  // until no effect is significant (a smaller cap leaves significant effects unnamed).
  int max_effects = kNumEffects;
  int verbose = 0;                   // 1: progress on stderr
  int simulation_replicas = 8;       // replicas of the base fit simulated (diagnose/simulated_comparison.hpp); 0: none
};

// One step of the forward selection: the tests against `model`, ranked, and the effect added.
struct SelectionStep {
  std::string model;
  std::vector<EffectTest> tests;
  std::optional<Effect> added;
};

// The gain of the extended model on the validation part: each fitted model's parameters held fixed,
// the frame states (and the target's tilt) refitted to the validation frames.
struct ModelGain {
  double validation_cost_base = 0.0;       // normalised cost (cost per degree of freedom)
  double validation_cost_extended = 0.0;
  double validation_rms_px_base = 0.0;     // reprojection RMS (px per coordinate), model-independent units
  double validation_rms_px_extended = 0.0;
  double visual_variance_base = 0.0;       // mean squared normalised corner residual (per row)
  double visual_variance_extended = 0.0;
  double inertial_variance_base = 0.0;     // mean squared whitened inertial residual (per row)
  double inertial_variance_extended = 0.0;
  int validation_frames = 0;
  double validation_neg2_log_likelihood_base = 0.0;  // Laplace, states integrated out (diagnose/model_gain.hpp)
  double validation_neg2_log_likelihood_extended = 0.0;
  // The extended fit's extrinsics against the base fit's (estimation part): d in
  // R_ext = R_base Exp(d), and p_imu_cam's change, with the extended fit's 1-sigma.
  Eigen::Vector3d rotation_change_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_change_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_translation_m = Eigen::Vector3d::Zero();
};

struct Diagnosis {
  std::string base_model;
  bool consistent = true;                 // no effect significant against the base model
  std::vector<EffectTest> effects;        // the tests against the base model, ranked
  std::vector<Effect> causes;             // in the order added
  DiagnosisModel extended;                // base + causes (equal to the base when consistent)
  std::string extended_model;
  std::vector<SelectionStep> steps;
  ModelGain gain;
  double family_alpha = 0.01;
  double pixel_sigma_px = 0.0;            // the base fit's corner noise (camera-only check; each extended fit re-estimates its own)
  int estimation_frames = 0;
  CalibrationResult base_fit;             // on the estimation part
  CalibrationResult extended_fit;
  SimulationComparison simulation_comparison;  // the base fit's residuals against data simulated from it
  double runtime_s = 0.0;
};

}  // namespace vic
