#include "estimate/calibrate.hpp"

#include "common/error.hpp"
#include "estimate/batch_ml.hpp"
#include "estimate/ekf_pem.hpp"

namespace vic {

CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options) {
  switch (backend) {
    case VIC_BACKEND_BATCH_ML:
      return calibrate_batch_ml(dataset, options);
    case VIC_BACKEND_EKF_PEM:
      return calibrate_ekf_pem(dataset, options);
  }
  throw Error(VIC_ERROR_INVALID_ARGUMENT, "unknown backend " + std::to_string(static_cast<int>(backend)));
}

}  // namespace vic
