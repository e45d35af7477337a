#include "estimate/calibrate.hpp"

#include "common/error.hpp"
#include "estimate/batch_ml.hpp"

namespace vic {

CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options) {
  switch (backend) {
    case VIC_BACKEND_BATCH_ML:
      return calibrate_batch_ml(dataset, options);
    case VIC_BACKEND_EKF_PEM:
      throw Error(VIC_ERROR_NOT_IMPLEMENTED, "the ekf-pem backend is not implemented yet");
  }
  throw Error(VIC_ERROR_INVALID_ARGUMENT, "unknown backend " + std::to_string(static_cast<int>(backend)));
}

}  // namespace vic
