#include "diagnose/model_fit.hpp"

#include "estimate/calibrate.hpp"

namespace vic {

CalibrationResult fit_model(const Dataset& dataset, const DiagnosisModel& model, const ModelFitRequest& request) {
  CalibrationOptions o = model_options(model, request.pixel_sigma_px, request.start);
  o.score_tests = request.score_tests;
  o.keep_residual_details = request.residual_details;
  return calibrate(dataset, VIC_BACKEND_BATCH_ML, o);
}

}  // namespace vic
