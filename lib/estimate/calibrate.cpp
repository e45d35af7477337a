#include "estimate/calibrate.hpp"

#include "common/error.hpp"

namespace vic {

CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options) {
  // The estimators land with their own issues (batch-ml, ekf-pem); until then this is the one
  // documented placeholder of the ABI.
  (void)dataset;
  (void)options;
  throw Error(VIC_ERROR_NOT_IMPLEMENTED,
              std::string("the ") + (backend == VIC_BACKEND_EKF_PEM ? "ekf-pem" : "batch-ml") +
                  " backend is not implemented yet");
}

}  // namespace vic
