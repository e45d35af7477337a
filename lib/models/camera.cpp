#include "models/camera.hpp"

#include <string>

#include "common/error.hpp"
#include "models/double_sphere.hpp"
#include "models/eucm.hpp"
#include "models/omni.hpp"
#include "models/pinhole.hpp"
#include "models/scaramuzza.hpp"

namespace vic {

void CameraModel::init() {
  if (width_ <= 0 || height_ <= 0) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera: resolution " + std::to_string(width_) + "x" + std::to_string(height_) +
                                         " must be positive");
  }
  if (!params_.allFinite()) throw Error(VIC_ERROR_BAD_INPUT, "camera: parameters must be finite");
  validate(params_);
  params_changed();
}

void CameraModel::set_params(const Eigen::VectorXd& params) {
  if (params.size() != params_.size()) {
    throw Error(VIC_ERROR_BAD_INPUT, std::string("camera ") + camera_model_name() + ": expected " +
                                         std::to_string(params_.size()) + " parameters, got " +
                                         std::to_string(params.size()));
  }
  if (!params.allFinite()) throw Error(VIC_ERROR_BAD_INPUT, "camera: parameters must be finite");
  validate(params);
  params_ = params;
  params_changed();
}

std::unique_ptr<CameraModel> make_camera(vic_camera_model type, const std::vector<double>& params, int width,
                                         int height) {
  const Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(params.data(), static_cast<Eigen::Index>(params.size()));
  switch (type) {
    case VIC_CAMERA_PINHOLE:
      return std::make_unique<PinholeCamera>(Distortion::Type::kNone, p, width, height);
    case VIC_CAMERA_PINHOLE_RADTAN:
      return std::make_unique<PinholeCamera>(Distortion::Type::kRadTan, p, width, height);
    case VIC_CAMERA_PINHOLE_EQUIDISTANT:
      return std::make_unique<PinholeCamera>(Distortion::Type::kEquidistant, p, width, height);
    case VIC_CAMERA_OMNI:
      return std::make_unique<OmniCamera>(Distortion::Type::kNone, p, width, height);
    case VIC_CAMERA_OMNI_RADTAN:
      return std::make_unique<OmniCamera>(Distortion::Type::kRadTan, p, width, height);
    case VIC_CAMERA_DS:
      return std::make_unique<DoubleSphereCamera>(p, width, height);
    case VIC_CAMERA_EUCM:
      return std::make_unique<EucmCamera>(p, width, height);
    case VIC_CAMERA_SCARAMUZZA:
      return std::make_unique<ScaramuzzaCamera>(p, width, height);
  }
  throw Error(VIC_ERROR_BAD_INPUT, "camera: unknown model " + std::to_string(static_cast<int>(type)));
}

std::unique_ptr<CameraModel> make_camera(const std::string& camera_model, const std::string& distortion_model,
                                         const std::vector<double>& intrinsics,
                                         const std::vector<double>& distortion, int width, int height) {
  // Kalibr writes "none" for models without distortion; an empty name means the same.
  const std::string dist = distortion_model.empty() ? "none" : distortion_model;
  struct Entry {
    const char* camera;
    const char* distortion;
    vic_camera_model type;
    int intrinsics;  // expected count
  };
  static const Entry kModels[] = {
      {"pinhole", "none", VIC_CAMERA_PINHOLE, 4},
      {"pinhole", "radtan", VIC_CAMERA_PINHOLE_RADTAN, 4},
      {"pinhole", "equidistant", VIC_CAMERA_PINHOLE_EQUIDISTANT, 4},
      {"omni", "none", VIC_CAMERA_OMNI, 5},
      {"omni", "radtan", VIC_CAMERA_OMNI_RADTAN, 5},
      {"ds", "none", VIC_CAMERA_DS, 6},
      {"eucm", "none", VIC_CAMERA_EUCM, 6},
      {"scaramuzza", "polynomial", VIC_CAMERA_SCARAMUZZA, 5},
  };
  for (const Entry& e : kModels) {
    if (camera_model != e.camera || dist != e.distortion) continue;
    if (static_cast<int>(intrinsics.size()) != e.intrinsics) {
      throw Error(VIC_ERROR_BAD_INPUT, "camera " + camera_model + "-" + dist + ": expected " +
                                           std::to_string(e.intrinsics) + " intrinsics, got " +
                                           std::to_string(intrinsics.size()));
    }
    std::vector<double> params = intrinsics;
    params.insert(params.end(), distortion.begin(), distortion.end());
    return make_camera(e.type, params, width, height);
  }
  throw Error(VIC_ERROR_BAD_INPUT, "camera: unsupported camera_model '" + camera_model + "' with distortion_model '" +
                                       dist +
                                       "' (supported: pinhole with none, radtan or equidistant; omni with none "
                                       "or radtan; ds, eucm with none; scaramuzza with polynomial)");
}

}  // namespace vic
