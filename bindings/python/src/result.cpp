// vic._vic.Result: a calibration (or a simulator's ground truth), its values as numpy arrays and
// to_dict(), the object `vic calibrate --json` prints (the same text, vic_result_json, parsed).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "bindings.hpp"

namespace vic::python {

void bind_result(py::module_& m) {
  py::class_<ResultHandle>(m, "Result", "A calibration result (vic.h's vic_result); immutable.")
      .def_property_readonly("backend", &ResultHandle::backend, "\"batch-ml\", \"ekf-pem\" or \"truth\".")
      .def_property_readonly("imu_model", &ResultHandle::imu_model)
      .def_property_readonly("converged", &ResultHandle::converged)
      .def_property_readonly("iterations", &ResultHandle::iterations)
      .def_property_readonly("runtime_s", &ResultHandle::runtime_s)
      .def_property_readonly("camera_count", &ResultHandle::camera_count)
      .def(
          "T_cam_imu", [](const ResultHandle& self, size_t camera) { return matrix(self.T_cam_imu(camera).data(), 4, 4); },
          py::arg("camera") = 0, "4x4: maps IMU-frame points into the camera frame.")
      .def("timeshift_cam_imu", &ResultHandle::timeshift_cam_imu, py::arg("camera") = 0,
           "s, t_imu = t_cam + timeshift_cam_imu.")
      .def("line_delay", &ResultHandle::line_delay, py::arg("camera") = 0, "s/row, or None (global shutter).")
      .def(
          "sigmas",
          [](const ResultHandle& self, size_t camera) {
            const Sigmas sigmas = self.sigmas(camera);
            py::dict out;
            out["sigma_rotation_rad"] = vector(sigmas.rotation_rad);
            out["sigma_translation_m"] = vector(sigmas.translation_m);
            out["sigma_timeshift_s"] = sigmas.timeshift_s;
            return out;
          },
          py::arg("camera") = 0, "1-sigma of d in R_cam_imu = R^ Exp(d) (rad), of p_imu_cam (m), of the shift (s).")
      .def(
          "extrinsic_covariance",
          [](const ResultHandle& self, size_t camera) { return matrix(self.extrinsic_covariance(camera).data(), 6, 6); },
          py::arg("camera") = 0, "6x6 covariance of (d, p_imu_cam).")
      .def_property_readonly(
          "gyro_scale_misalignment",
          [](const ResultHandle& self) { return matrix(self.imu_matrix(VIC_MATRIX_GYRO_SCALE_MISALIGNMENT).data(), 3, 3); },
          "S_g")
      .def_property_readonly(
          "gyro_g_sensitivity",
          [](const ResultHandle& self) { return matrix(self.imu_matrix(VIC_MATRIX_GYRO_G_SENSITIVITY).data(), 3, 3); },
          "T_g")
      .def_property_readonly(
          "accel_scale_misalignment",
          [](const ResultHandle& self) { return matrix(self.imu_matrix(VIC_MATRIX_ACCEL_SCALE_MISALIGNMENT).data(), 3, 3); },
          "S_a")
      .def_property_readonly(
          "gyro_bias", [](const ResultHandle& self) { return vector(self.vector3(VIC_VECTOR_GYRO_BIAS)); },
          "Mean over the dataset, rad/s.")
      .def_property_readonly(
          "accel_bias", [](const ResultHandle& self) { return vector(self.vector3(VIC_VECTOR_ACCEL_BIAS)); },
          "Mean over the dataset, m/s^2.")
      .def_property_readonly(
          "gravity_target", [](const ResultHandle& self) { return vector(self.vector3(VIC_VECTOR_GRAVITY_TARGET)); },
          "g expressed in the target frame, m/s^2.")
      .def_property_readonly("reprojection_rms_px", &ResultHandle::reprojection_rms_px)
      .def_property_readonly("normalized_cost", &ResultHandle::normalized_cost)
      .def(
          "check_gate",
          [](ResultHandle& self, const std::string& name, double value) {
            // vic.hpp has no gate wrapper yet: the C ABI's vic_result_check_gate, checked as vic.hpp does.
            int passed = 0;
            double actual = 0.0;
            const vic_status status = vic_result_check_gate(self.get(), name.c_str(), value, &passed, &actual);
            detail::check(status, self ? vic_result_errmsg(self.get()) : vic_last_errmsg());
            return py::make_tuple(passed != 0, actual);
          },
          py::arg("name"), py::arg("value"),
          "(passed, actual) of a quality gate (`vic calibrate --gate NAME=VALUE`); the check is recorded "
          "in the result's JSON \"gates\".")
      .def(
          "corner_residuals",
          [](const ResultHandle& self) {
            const CornerResiduals c = self.corner_residuals();
            const py::ssize_t n = static_cast<py::ssize_t>(c.point_id.size());
            py::dict out;
            out["frame_index"] = py::array_t<int32_t>(n, c.frame_index.data());
            out["stamp_ns"] = py::array_t<int64_t>(n, c.stamp_ns.data());
            out["point_id"] = py::array_t<int32_t>(n, c.point_id.data());
            out["uv"] = matrix(c.uv.data(), n, 2);
            out["residual"] = matrix(c.residual.data(), n, 2);
            return out;
          },
          "Per corner in the solve (calibrate(..., keep_residual_details=True)): frame_index (into "
          "frame_states()), stamp_ns, point_id, uv (n, 2; measured px) and residual (n, 2; (projected - "
          "measured) / pixel sigma). vic.Error(INVALID_ARGUMENT) without details.")
      .def(
          "frame_states",
          [](const ResultHandle& self) {
            const FrameStates f = self.frame_states();
            const py::ssize_t n = static_cast<py::ssize_t>(f.stamp_ns.size());
            py::array_t<double> R_W_B({n, py::ssize_t{3}, py::ssize_t{3}});
            std::copy(f.R_W_B.begin(), f.R_W_B.end(), R_W_B.mutable_data());
            py::dict out;
            out["stamp_ns"] = py::array_t<int64_t>(n, f.stamp_ns.data());
            out["R_W_B"] = R_W_B;
            out["p_W_B"] = matrix(f.p_W_B.data(), n, 3);
            out["v_W_B"] = matrix(f.v_W_B.data(), n, 3);
            out["gyro_bias"] = matrix(f.gyro_bias.data(), n, 3);
            out["accel_bias"] = matrix(f.accel_bias.data(), n, 3);
            out["R_W_T"] = matrix(self.R_W_T().data(), 3, 3);
            return out;
          },
          "Per frame in the solve (calibrate(..., keep_residual_details=True)): stamp_ns, R_W_B (n, 3, 3), "
          "p_W_B (m), v_W_B (m/s), gyro_bias (rad/s), accel_bias (m/s^2), each (n, 3), and R_W_T (3, 3): "
          "p_T_B = R_W_T^T p_W_B. vic.Error(INVALID_ARGUMENT) without details.")
      .def("to_json", &ResultHandle::json, "The JSON text `vic calibrate --json` prints.")
      .def(
          "to_dict", [](const ResultHandle& self) { return py::module_::import("json").attr("loads")(self.json()); },
          "The object `vic calibrate --json` prints, with the same numbers.")
      .def(
          "write_json",
          [](const ResultHandle& self, const std::filesystem::path& path) { self.write_json(path.string()); },
          py::arg("path"), "Writes the JSON atomically.")
      .def(
          "write_yaml",
          [](const ResultHandle& self, const std::filesystem::path& path) { self.write_yaml(path.string()); },
          py::arg("path"), "Writes the YAML atomically.");

  m.def(
      "gate_names",
      [] {
        std::vector<std::string> names;
        for (size_t i = 0; i < vic_gate_count(); ++i) names.emplace_back(vic_gate_name(i));
        return names;
      },
      "The quality gates libvic knows (vic_gate_name).");
}

}  // namespace vic::python
