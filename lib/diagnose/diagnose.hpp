// The diagnosis (conventions.md "vic diagnose"):
//   1. split the data (diagnose/data_split.hpp) and fit the base model to the estimation part;
//   2. compare the base fit's residual statistics with those of data simulated from the fit
//      (diagnose/simulated_comparison.hpp): what the simulation gets wrong;
//   3. test every effect of the vocabulary against the base model (diagnose/effects.hpp), ranked,
//      Holm-corrected at options.family_alpha;
//   4. add the strongest significant effect, refit, repeat (diagnose/forward_selection.hpp);
//   5. measure the extended model's gain on the validation part (diagnose/model_gain.hpp).
#pragma once

#include "diagnose/diagnosis.hpp"
#include "models/dataset.hpp"

namespace vic {

// Throws vic::Error: VIC_ERROR_INVALID_ARGUMENT for options out of range, and what vic::calibrate
// throws (VIC_ERROR_BAD_INPUT, VIC_ERROR_NOT_OBSERVABLE, VIC_ERROR_DIVERGED) for the base fit.
Diagnosis diagnose(const Dataset& dataset, const DiagnosisOptions& options);

}  // namespace vic
