// vic._vic.Dataset: a dataset loaded from a folder or built from numpy arrays, and read back as arrays.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <mutex>
#include <optional>
#include <utility>

#include "bindings.hpp"

namespace vic::python {
namespace {

// Camera model names: Kalibr's camera_model and distortion_model joined by '-' ("pinhole-radtan").
const std::vector<std::pair<std::string, vic_camera_model>>& camera_models() {
  static const std::vector<std::pair<std::string, vic_camera_model>> models = {
      {"pinhole", VIC_CAMERA_PINHOLE},   {"pinhole-radtan", VIC_CAMERA_PINHOLE_RADTAN},
      {"pinhole-equidistant", VIC_CAMERA_PINHOLE_EQUIDISTANT},
      {"omni", VIC_CAMERA_OMNI},         {"omni-radtan", VIC_CAMERA_OMNI_RADTAN},
      {"ds", VIC_CAMERA_DS},             {"eucm", VIC_CAMERA_EUCM},
      {"scaramuzza", VIC_CAMERA_SCARAMUZZA}};
  return models;
}

vic_camera_model camera_model_from_name(const std::string& name) {
  std::string known;
  for (const auto& [model_name, model] : camera_models()) {
    if (model_name == name) return model;
    known += (known.empty() ? "" : ", ") + model_name;
  }
  invalid_argument("unknown camera model '" + name + "' (known: " + known + ")");
}

std::string camera_model_name(vic_camera_model model) {
  for (const auto& [model_name, value] : camera_models()) {
    if (value == model) return model_name;
  }
  invalid_argument("unknown camera model value " + std::to_string(static_cast<int>(model)));
}

py::tuple frame_tuple(const FramePoints& frame) {
  const auto n = static_cast<py::ssize_t>(frame.point_ids.size());
  py::array_t<int32_t> ids(n);
  std::copy(frame.point_ids.begin(), frame.point_ids.end(), ids.mutable_data());
  return py::make_tuple(frame.t_ns, ids, matrix(frame.uv.data(), n, 2), matrix(frame.p_target.data(), n, 3));
}

py::dict camera_dict(const CameraInfo& info) {
  py::dict out;
  out["name"] = info.name;
  out["model"] = camera_model_name(info.model);
  out["params"] = vector(info.params.data(), static_cast<py::ssize_t>(info.params.size()));
  out["width"] = info.width;
  out["height"] = info.height;
  return out;
}

py::dict target_dict(const TargetInfo& info) {
  py::dict out;
  if (info.type == VIC_TARGET_APRILGRID) {
    out["target_type"] = "aprilgrid";
    out["tagRows"] = info.rows;
    out["tagCols"] = info.cols;
    out["tagSize"] = info.size_or_row_spacing;
    out["tagSpacing"] = info.spacing_or_col_spacing;
    out["tagBorderBits"] = info.border_bits;
  } else {
    out["target_type"] = "checkerboard";
    out["targetRows"] = info.rows;
    out["targetCols"] = info.cols;
    out["rowSpacingMeters"] = info.size_or_row_spacing;
    out["colSpacingMeters"] = info.spacing_or_col_spacing;
  }
  return out;
}

py::dict imu_noise_dict(const ImuNoiseInfo& noise) {
  py::dict out;
  out["gyroscope_noise_density"] = noise.gyroscope_noise_density;
  out["gyroscope_random_walk"] = noise.gyroscope_random_walk;
  out["accelerometer_noise_density"] = noise.accelerometer_noise_density;
  out["accelerometer_random_walk"] = noise.accelerometer_random_walk;
  out["update_rate"] = noise.update_rate;
  return out;
}

// A change of the dataset: without the GIL, under the exclusive lock.
template <typename F>
void change(Dataset& dataset, F&& f) {
  py::gil_scoped_release release;
  std::unique_lock lock(dataset.mutex);
  f(dataset.handle);
}

}  // namespace

void bind_dataset(py::module_& m) {
  py::class_<Dataset>(m, "Dataset", "IMU samples, camera frames of target-point correspondences, the camera, "
                                    "the target and the IMU noise (vic.h's vic_dataset).")
      .def(py::init([] {
             auto dataset = std::make_unique<Dataset>();
             dataset->handle = DatasetHandle::create();
             return dataset;
           }),
           "An empty dataset, to fill from arrays.")
      .def_static(
          "load",
          [](const std::filesystem::path& folder, const std::optional<std::filesystem::path>& camchain,
             const std::optional<std::filesystem::path>& imu, const std::optional<std::filesystem::path>& target) {
            const auto text = [](const std::optional<std::filesystem::path>& path) {
              return path ? path->string() : std::string();
            };
            const DatasetFileOverrides overrides{text(camchain), text(imu), text(target)};
            auto dataset = std::make_unique<Dataset>();
            py::gil_scoped_release release;
            dataset->handle = DatasetHandle::load(folder.string(), overrides);
            return dataset;
          },
          py::arg("folder"), py::arg("camchain") = py::none(), py::arg("imu") = py::none(),
          py::arg("target") = py::none(),
          "Loads a dataset folder (EuRoC layout); camchain, imu, target replace the folder's yaml files.")
      .def(
          "write",
          [](const Dataset& self, const std::filesystem::path& folder) {
            py::gil_scoped_release release;
            std::shared_lock lock(self.mutex);
            self.handle.write(folder.string());
          },
          py::arg("folder"), "Writes the dataset folder (EuRoC layout, files replaced atomically).")
      .def(
          "add_imu",
          [](Dataset& self, const Int64Array& t_ns, const DoubleArray& gyro, const DoubleArray& accel) {
            if (t_ns.ndim() != 1) invalid_argument("add_imu: t_ns must be a vector of int64 nanoseconds");
            const std::vector<int64_t> stamps(t_ns.data(), t_ns.data() + t_ns.size());
            const auto n = static_cast<py::ssize_t>(stamps.size());
            const std::vector<double> w = rows_of(gyro, 3, "add_imu: gyro", n);
            const std::vector<double> a = rows_of(accel, 3, "add_imu: accel", n);
            change(self, [&](DatasetHandle& handle) { handle.add_imu(stamps, w, a); });
          },
          py::arg("t_ns"), py::arg("gyro"), py::arg("accel"),
          "Appends IMU samples: t_ns (n,) int64 ns, gyro (n, 3) rad/s, accel (n, 3) m/s^2, IMU frame.")
      .def(
          "set_camera",
          [](Dataset& self, size_t camera, const std::string& model, const DoubleArray& params, int width, int height,
             const std::string& name) {
            const vic_camera_model value = camera_model_from_name(model);
            const std::vector<double> p = rows_of(params, 0, "set_camera: params");
            change(self, [&](DatasetHandle& handle) { handle.set_camera(camera, name, value, p, width, height); });
          },
          py::arg("camera"), py::arg("model"), py::arg("params"), py::arg("width"), py::arg("height"),
          py::arg("name") = "",
          "Sets camera `camera` (== camera_count adds one): model 'pinhole-radtan', ...; params as vic.h lists.")
      .def(
          "add_frame",
          [](Dataset& self, size_t camera, int64_t t_ns, const Int32Array& point_ids, const DoubleArray& uv,
             const DoubleArray& p_target) {
            if (point_ids.ndim() != 1) invalid_argument("add_frame: point_ids must be a vector of int32");
            const std::vector<int32_t> ids(point_ids.data(), point_ids.data() + point_ids.size());
            const auto n = static_cast<py::ssize_t>(ids.size());
            const std::vector<double> pixels = rows_of(uv, 2, "add_frame: uv", n);
            const std::vector<double> points = rows_of(p_target, 3, "add_frame: p_target", n);
            change(self, [&](DatasetHandle& handle) { handle.add_frame(camera, t_ns, ids, pixels, points); });
          },
          py::arg("camera"), py::arg("t_ns"), py::arg("point_ids"), py::arg("uv"), py::arg("p_target"),
          "Appends a frame: point_ids (n,), uv (n, 2) px, p_target (n, 3) m in the target frame.")
      .def(
          "set_target_aprilgrid",
          [](Dataset& self, int tag_rows, int tag_cols, double tag_size, double tag_spacing, int border_bits) {
            change(self, [&](DatasetHandle& handle) {
              handle.set_target_aprilgrid(tag_rows, tag_cols, tag_size, tag_spacing, border_bits);
            });
          },
          py::arg("tag_rows"), py::arg("tag_cols"), py::arg("tag_size"), py::arg("tag_spacing"),
          py::arg("border_bits") = 2)
      .def(
          "set_target_checkerboard",
          [](Dataset& self, int rows, int cols, double row_spacing, double col_spacing) {
            change(self, [&](DatasetHandle& handle) {
              handle.set_target_checkerboard(rows, cols, row_spacing, col_spacing);
            });
          },
          py::arg("rows"), py::arg("cols"), py::arg("row_spacing"), py::arg("col_spacing"))
      .def(
          "set_imu_noise",
          [](Dataset& self, double gyroscope_noise_density, double gyroscope_random_walk,
             double accelerometer_noise_density, double accelerometer_random_walk, double update_rate) {
            const ImuNoiseInfo noise{gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density,
                                     accelerometer_random_walk, update_rate};
            change(self, [&](DatasetHandle& handle) { handle.set_imu_noise(noise); });
          },
          py::arg("gyroscope_noise_density"), py::arg("gyroscope_random_walk"),
          py::arg("accelerometer_noise_density"), py::arg("accelerometer_random_walk"), py::arg("update_rate"),
          "Kalibr imu.yaml's continuous-time densities and the sample rate (Hz).")
      .def_property_readonly("imu_count",
                             [](const Dataset& self) {
                               std::shared_lock lock(self.mutex);
                               return self.handle.imu_count();
                             })
      .def_property_readonly("camera_count",
                             [](const Dataset& self) {
                               std::shared_lock lock(self.mutex);
                               return self.handle.camera_count();
                             })
      .def(
          "frame_count",
          [](const Dataset& self, size_t camera) {
            std::shared_lock lock(self.mutex);
            return self.handle.frame_count(camera);
          },
          py::arg("camera") = 0)
      .def(
          "corner_count",
          [](const Dataset& self, size_t camera) {
            std::shared_lock lock(self.mutex);
            return self.handle.corner_count(camera);
          },
          py::arg("camera") = 0)
      .def(
          "imu",
          [](const Dataset& self) {
            ImuSamples samples;
            {
              py::gil_scoped_release release;
              std::shared_lock lock(self.mutex);
              samples = self.handle.imu();
            }
            const auto n = static_cast<py::ssize_t>(samples.t_ns.size());
            py::array_t<int64_t> t_ns(n);
            std::copy(samples.t_ns.begin(), samples.t_ns.end(), t_ns.mutable_data());
            return py::make_tuple(t_ns, matrix(samples.gyro.data(), n, 3), matrix(samples.accel.data(), n, 3));
          },
          "(t_ns (n,) int64, gyro (n, 3) rad/s, accel (n, 3) m/s^2).")
      .def(
          "frame",
          [](const Dataset& self, size_t camera, size_t frame) {
            FramePoints points;
            {
              std::shared_lock lock(self.mutex);
              points = self.handle.frame(camera, frame);
            }
            return frame_tuple(points);
          },
          py::arg("camera"), py::arg("frame"), "(t_ns, point_ids (n,), uv (n, 2) px, p_target (n, 3) m).")
      .def(
          "frames",
          [](const Dataset& self, size_t camera) {
            std::vector<FramePoints> frames;
            {
              py::gil_scoped_release release;
              std::shared_lock lock(self.mutex);
              const size_t n = self.handle.frame_count(camera);
              if (camera >= self.handle.camera_count()) {
                invalid_argument("frames: camera " + std::to_string(camera) + " out of range");
              }
              frames.reserve(n);
              for (size_t i = 0; i < n; ++i) frames.push_back(self.handle.frame(camera, i));
            }
            py::list out;
            for (const FramePoints& frame : frames) out.append(frame_tuple(frame));
            return out;
          },
          py::arg("camera") = 0, "Every frame of the camera, as frame() gives them.")
      .def(
          "camera",
          [](const Dataset& self, size_t camera) {
            std::shared_lock lock(self.mutex);
            return camera_dict(self.handle.camera(camera));
          },
          py::arg("camera") = 0, "{name, model, params, width, height}.")
      .def_property_readonly("target",
                             [](const Dataset& self) {
                               std::shared_lock lock(self.mutex);
                               return target_dict(self.handle.target());
                             },
                             "The target as Kalibr's target.yaml keys.")
      .def_property_readonly("imu_noise",
                             [](const Dataset& self) {
                               std::shared_lock lock(self.mutex);
                               return imu_noise_dict(self.handle.imu_noise());
                             },
                             "The IMU noise as Kalibr's imu.yaml keys.");

  m.def(
      "camera_model_names",
      [] {
        std::vector<std::string> names;
        for (const auto& entry : camera_models()) names.push_back(entry.first);
        return names;
      },
      "The camera model names Dataset.set_camera accepts.");
}

}  // namespace vic::python
