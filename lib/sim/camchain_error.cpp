#include "sim/camchain_error.hpp"

#include <string>
#include <vector>

#include "common/error.hpp"

namespace vic {
namespace {

// Where a model's scale (fu, fv; Scaramuzza: s_x, s_theta, s_y) and principal point sit in its
// parameter vector (vic.h's order).
struct IntrinsicsLayout {
  int first_scale, num_scales, first_principal_point;
};

IntrinsicsLayout intrinsics_layout(vic_camera_model type) {
  switch (type) {
    case VIC_CAMERA_PINHOLE:
    case VIC_CAMERA_PINHOLE_RADTAN:
    case VIC_CAMERA_PINHOLE_EQUIDISTANT:
      return {0, 2, 2};
    case VIC_CAMERA_OMNI:
    case VIC_CAMERA_OMNI_RADTAN:
      return {1, 2, 3};
    case VIC_CAMERA_DS:
    case VIC_CAMERA_EUCM:
      return {2, 2, 4};
    case VIC_CAMERA_SCARAMUZZA:
      return {0, 3, 3};
  }
  throw Error(VIC_ERROR_INTERNAL, "intrinsics_layout: unknown camera model");
}

}  // namespace

std::unique_ptr<CameraModel> apply_camchain_error(const CameraModel& truth, const CamchainError& error) {
  const int num_distortion = truth.num_params() - truth.num_intrinsics();
  if (!error.distortion_delta.empty() && static_cast<int>(error.distortion_delta.size()) != num_distortion) {
    throw_bad_input("", 0, "distortion_delta needs one value per distortion coefficient (" +
                               std::to_string(num_distortion) + "), got " +
                               std::to_string(error.distortion_delta.size()));
  }
  std::vector<double> params(truth.params().data(), truth.params().data() + truth.num_params());
  const IntrinsicsLayout layout = intrinsics_layout(truth.type());
  for (int i = 0; i < layout.num_scales; ++i) params[layout.first_scale + i] *= error.focal_scale;
  params[layout.first_principal_point] += error.principal_point_offset_px.x();
  params[layout.first_principal_point + 1] += error.principal_point_offset_px.y();
  for (size_t i = 0; i < error.distortion_delta.size(); ++i) {
    params[truth.num_intrinsics() + i] += error.distortion_delta[i];
  }
  try {
    return make_camera(truth.type(), params, truth.width(), truth.height());
  } catch (const Error& e) {
    if (e.status() != VIC_ERROR_BAD_INPUT) throw;
    throw_bad_input("", 0, std::string("the written camera is invalid: ") + e.what());
  }
}

}  // namespace vic
