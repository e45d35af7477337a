// Kalibr's output files (io/kalibr_out): the scale-misalignment mapping against Kalibr's model
// equations evaluated directly, exact round trips write -> read back, and a 2-camera camchain as
// Kalibr writes it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <sstream>

#include "io/kalibr_out.hpp"
#include "io/kalibr_yaml.hpp"
#include "io/number_format.hpp"
#include "test_io_util.hpp"

namespace vic::test {
namespace {

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// vic's full model: S_g lower triangular, T_g full, S_a full (not triangular in any simple way).
ImuIntrinsics full_intrinsics() {
  ImuIntrinsics imu;
  imu.S_g << 1.002, 0.0, 0.0, 0.0031, 0.997, 0.0, -0.0022, 0.0014, 1.004;
  imu.T_g << 1e-4, -2e-4, 3e-5, 4e-5, 5e-4, -6e-5, 7e-5, 8e-5, -9e-4;
  const Eigen::Matrix3d L = (Eigen::Matrix3d() << 0.995, 0, 0, 0.004, 1.003, 0, -0.002, 0.006, 0.999).finished();
  imu.S_a = L * rotation(0.02, Eigen::Vector3d(1, -2, 0.5));
  return imu;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(KalibrImuMapping, DecomposesSaIntoLowerTriangularTimesRotation) {
  const Eigen::Matrix3d L = (Eigen::Matrix3d() << 0.995, 0, 0, 0.004, 1.003, 0, -0.002, 0.006, 0.999).finished();
  const Eigen::Matrix3d Q = rotation(0.02, Eigen::Vector3d(1, -2, 0.5));
  ImuIntrinsics imu = full_intrinsics();
  imu.S_a = L * Q;
  const KalibrImuIntrinsics k = kalibr_imu_intrinsics(imu);
  // The decomposition is unique with a positive diagonal: M_accel = L and C_gyro_i = R_B_i = Q^T.
  EXPECT_LT((k.M_accel - L).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((k.C_gyro_i - Q.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  for (const auto& [r, c] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
    EXPECT_EQ(k.M_accel(r, c), 0.0);
    EXPECT_FALSE(std::signbit(k.M_accel(r, c))) << "written as -0.0";
  }
  EXPECT_EQ(k.M_gyro, imu.S_g);
  EXPECT_EQ(k.A, imu.T_g);
}

TEST(KalibrImuMapping, KalibrModelPredictsTheSameMeasurements) {
  // Kalibr's IccScaledMisalignedImu in its IMU frame i: a~ = M_accel a_i, w~ = M_gyro C_gyro_i w_i +
  // A C_gyro_i a_i, with w_i = R_i_B w_B, a_i = R_i_B a_B, R_i_B = C_gyro_i^T (the gyro frame is B).
  const ImuIntrinsics imu = full_intrinsics();
  const KalibrImuIntrinsics k = kalibr_imu_intrinsics(imu);
  const Eigen::Matrix3d R_i_B = k.C_gyro_i.transpose();
  const Eigen::Vector3d b_g(0.01, -0.02, 0.03), b_a(-0.1, 0.2, 0.05);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d w_B = Eigen::Vector3d(0.3, -1.1, 0.7) * (trial + 1);
    const Eigen::Vector3d a_B = Eigen::Vector3d(-2.0, 9.0, 1.5) + Eigen::Vector3d(0.4, 0.1, -0.3) * trial;
    const Eigen::Vector3d w_i = R_i_B * w_B, a_i = R_i_B * a_B;
    const Eigen::Vector3d gyro_kalibr = k.M_gyro * (k.C_gyro_i * w_i) + k.A * (k.C_gyro_i * a_i) + b_g;
    const Eigen::Vector3d accel_kalibr = k.M_accel * a_i + b_a;
    EXPECT_LT((gyro_kalibr - imu.gyro(w_B, a_B, b_g)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((accel_kalibr - imu.accel(a_B, b_a)).cwiseAbs().maxCoeff(), 1e-12);
  }
  // A point's camera coordinates are the same through either frame.
  Eigen::Matrix4d T_cam_B = Eigen::Matrix4d::Identity();
  T_cam_B.topLeftCorner<3, 3>() = rotation(1.2, Eigen::Vector3d(0.2, 1, -0.4));
  T_cam_B.topRightCorner<3, 1>() << 0.05, -0.01, 0.02;
  const Eigen::Matrix4d T_cam_i = kalibr_T_cam_imu(T_cam_B, k);
  const Eigen::Vector3d p_B(0.3, -0.2, 1.0);
  const Eigen::Vector3d p_cam_direct = T_cam_B.topLeftCorner<3, 3>() * p_B + T_cam_B.topRightCorner<3, 1>();
  const Eigen::Vector3d p_cam_kalibr = T_cam_i.topLeftCorner<3, 3>() * (R_i_B * p_B) + T_cam_i.topRightCorner<3, 1>();
  EXPECT_LT((p_cam_direct - p_cam_kalibr).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((T_cam_imu_from_kalibr(T_cam_i, k) - T_cam_B).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(KalibrImuMapping, CalibratedIsTheIdentityAndBadSaIsRejected) {
  const KalibrImuIntrinsics k = kalibr_imu_intrinsics(ImuIntrinsics());
  EXPECT_EQ(k.M_accel, Eigen::Matrix3d::Identity());
  EXPECT_EQ(k.C_gyro_i, Eigen::Matrix3d::Identity());
  ImuIntrinsics reflected;
  reflected.S_a(2, 2) = -1.0;
  try {
    kalibr_imu_intrinsics(reflected);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_INVALID_ARGUMENT);
  }
}

class KalibrOut : public IoTest {
 protected:
  // A 2-camera result of the full IMU model and a dataset holding the cameras' intrinsics and noise.
  void SetUp() override {
    IoTest::SetUp();
    result.backend = "batch-ml";
    result.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
    result.converged = true;
    result.imu = full_intrinsics();
    result.gravity_target << 0.12, -0.3, -9.8;
    for (int c = 0; c < 2; ++c) {
      CameraCalibration cam;
      cam.name = "cam" + std::to_string(c);
      cam.T_cam_imu.topLeftCorner<3, 3>() = rotation(1.5 + 0.1 * c, Eigen::Vector3d(0.1, 0.2, 1.0));
      cam.T_cam_imu.topRightCorner<3, 1>() << -0.0216 + 0.11 * c, -0.0647, 0.0098 + 1.0 / 3.0;
      cam.timeshift_cam_imu = 0.0031 - 1e-4 * c;
      result.cameras.push_back(cam);
      CameraStream stream;
      stream.name = cam.name;
      stream.model = make_camera(VIC_CAMERA_PINHOLE_RADTAN,
                                 {458.654 + c, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359,
                                  1.76187114e-05},
                                 752, 480);
      dataset.cameras.push_back(stream);
    }
    dataset.has_imu_noise = true;
    dataset.imu_noise.gyroscope_noise_density = 1.6968e-04;
    dataset.imu_noise.accelerometer_random_walk = 3.0e-3 / 7.0;
    dataset.imu_noise.update_rate = 200.0;
  }

  CalibrationResult result;
  Dataset dataset;
};

TEST_F(KalibrOut, WriteThenReadBackGivesTheSameNumbers) {
  write_kalibr_outputs(result, dataset, path("out"));
  const std::vector<CamchainCamera> cameras = read_camchain_yaml(path("out/camchain-imucam.yaml"));
  const KalibrImuFile imu = read_kalibr_imu_file(path("out/imu.yaml"));
  EXPECT_EQ(imu.model, "scale-misalignment");
  EXPECT_EQ(imu.noise.gyroscope_noise_density, dataset.imu_noise.gyroscope_noise_density);
  EXPECT_EQ(imu.noise.gyroscope_random_walk, dataset.imu_noise.gyroscope_random_walk);
  EXPECT_EQ(imu.noise.accelerometer_noise_density, dataset.imu_noise.accelerometer_noise_density);
  EXPECT_EQ(imu.noise.accelerometer_random_walk, dataset.imu_noise.accelerometer_random_walk);
  EXPECT_EQ(imu.noise.update_rate, dataset.imu_noise.update_rate);
  // The noise reader takes Kalibr's nested imu0 layout too.
  EXPECT_EQ(read_imu_yaml(path("out/imu.yaml")).accelerometer_random_walk, dataset.imu_noise.accelerometer_random_walk);

  // The written numbers are exact (shortest round-trip decimals), so reading them back gives the
  // Kalibr terms bit for bit, and vic's terms to rounding of the decomposition.
  const KalibrImuIntrinsics written = kalibr_imu_intrinsics(result.imu);
  EXPECT_EQ(imu.intrinsics.M_accel, written.M_accel);
  EXPECT_EQ(imu.intrinsics.M_gyro, written.M_gyro);
  EXPECT_EQ(imu.intrinsics.A, written.A);
  EXPECT_EQ(imu.intrinsics.C_gyro_i, written.C_gyro_i);
  const ImuIntrinsics back = imu_intrinsics_from_kalibr(imu.intrinsics);
  EXPECT_EQ(back.S_g, result.imu.S_g);
  EXPECT_EQ(back.T_g, result.imu.T_g);
  EXPECT_LT((back.S_a - result.imu.S_a).cwiseAbs().maxCoeff(), 1e-14);

  ASSERT_EQ(cameras.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    ASSERT_TRUE(cameras[c].T_cam_imu.has_value());
    EXPECT_LT((T_cam_imu_from_kalibr(*cameras[c].T_cam_imu, imu.intrinsics) - result.cameras[c].T_cam_imu)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-14);
    EXPECT_EQ(cameras[c].timeshift_cam_imu, result.cameras[c].timeshift_cam_imu);
    EXPECT_EQ(cameras[c].model->params(), dataset.cameras[c].model->params());
    EXPECT_EQ(cameras[c].model->width(), 752);
    EXPECT_EQ(cameras[c].rostopic, "/cam" + std::to_string(c) + "/image_raw");
    ASSERT_TRUE(cameras[c].cam_overlaps.has_value());
  }
  EXPECT_FALSE(cameras[0].T_cn_cnm1.has_value());
  ASSERT_TRUE(cameras[1].T_cn_cnm1.has_value());
  // Kalibr chains the cameras: T_c1_imu = T_c1_c0 T_c0_imu.
  EXPECT_LT(((*cameras[1].T_cn_cnm1) * (*cameras[0].T_cam_imu) - *cameras[1].T_cam_imu).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(KalibrOut, CalibratedModelKeepsTheFrameAndWritesKalibrsCalibratedModel) {
  result.imu = ImuIntrinsics();
  result.imu_model = VIC_IMU_CALIBRATED;
  write_kalibr_outputs(result, dataset, path("out"));
  const std::string imu_text = read_text(path("out/imu.yaml"));
  EXPECT_EQ(imu_text.find("accelerometers"), std::string::npos);
  EXPECT_NE(imu_text.find("model: calibrated"), std::string::npos);
  EXPECT_EQ(read_kalibr_imu_file(path("out/imu.yaml")).model, "calibrated");
  const std::vector<CamchainCamera> cameras = read_camchain_yaml(path("out/camchain-imucam.yaml"));
  EXPECT_EQ(*cameras[0].T_cam_imu, result.cameras[0].T_cam_imu);
}

TEST_F(KalibrOut, ResultsTextHasKalibrsSections) {
  result.reprojection_rms_px = 0.25;
  const std::string text = kalibr_results_text(result, dataset);
  for (const char* line : {"Calibration results", "Normalized Residuals", "Reprojection error (cam0) [px]:",
                           "Gyroscope error (imu0) [rad/s]:", "Accelerometer error (imu0) [m/s^2]:",
                           "T_ci:  (imu0 to cam0):", "T_ic:  (cam0 to imu0):",
                           "timeshift cam0 to imu0: [s] (t_imu = t_cam + shift)\n0.0031\n", "Baseline (cam0 to cam1):",
                           "Gravity vector in target coords: [m/s^2]\n[0.12, -0.3, -9.8]", "IMU configuration",
                           "Model: scale-misalignment", "C_gyro_i:", "Calibration configuration"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
  // Kalibr's [px] figure is the RMS of |e| per corner: sqrt(2) x the per-axis RMS.
  EXPECT_NE(text.find("[px]:     rms " + format_double(std::sqrt(2.0) * 0.25)), std::string::npos);
}

// With the residual details, the corner lines are Kalibr's mean, median and (population) std of the
// error norms: here |r| = 1, 1, 5, 2 sigmas (mean 2.25, median 1.5, variance 10.75 / 4) and
// sigma = 0.5 px.
TEST_F(KalibrOut, ResultsTextWithDetailsHasKalibrsNormStatistics) {
  result.cameras.resize(1);
  dataset.cameras.resize(1);
  result.pixel_sigma_px = 0.5;
  result.details.emplace();
  for (const auto& r : {std::pair<double, double>(0.0, 1.0), {1.0, 0.0}, {3.0, 4.0}, {0.0, -2.0}}) {
    CornerResidual c;
    c.du = r.first;
    c.dv = r.second;
    result.details->corners.push_back(c);
  }
  const std::string text = kalibr_results_text(result, dataset);
  EXPECT_NE(text.find("Reprojection error (cam0):     mean 2.25, median 1.5, std: " + format_double(std::sqrt(2.6875)) +
                      "\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Reprojection error (cam0) [px]:     mean 1.125, median 0.75, std: " +
                      format_double(std::sqrt(0.671875)) + "\n"),
            std::string::npos)
      << text;
  // Without details: the RMS lines.
  result.details.reset();
  result.reprojection_rms_px = 0.25;
  EXPECT_NE(kalibr_results_text(result, dataset).find("[px]:     rms " + format_double(std::sqrt(2.0) * 0.25)),
            std::string::npos);
}

TEST_F(KalibrOut, MissingNoiseOrIntrinsicsIsRefusedAndNothingIsWritten) {
  Dataset without_noise = dataset;
  without_noise.has_imu_noise = false;
  EXPECT_THROW(write_kalibr_outputs(result, without_noise, path("none")), Error);
  Dataset without_cameras = dataset;
  without_cameras.cameras.clear();
  EXPECT_THROW(write_kalibr_outputs(result, without_cameras, path("none")), Error);
  EXPECT_FALSE(fs::exists(path("none")));
}

TEST_F(KalibrOut, ImuFileChecksItsMatrices) {
  write("bad.yaml",
        "imu0:\n"
        "  accelerometer_noise_density: 0.002\n  accelerometer_random_walk: 0.003\n"
        "  accelerometers:\n    M: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
        "  gyroscope_noise_density: 0.0002\n  gyroscope_random_walk: 0.00002\n"
        "  gyroscopes:\n"
        "    A: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]\n"
        "    C_gyro_i: [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
        "    M: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
        "  model: scale-misalignment\n  update_rate: 200.0\n");
  expect_bad_input([&] { read_kalibr_imu_file(path("bad.yaml")); }, path("bad.yaml") + ":10:", "rotation");
}

// A camchain.yaml as kalibr_calibrate_cameras writes it for a stereo pair (EuRoC's intrinsics, a
// baseline like EuRoC's): cam1 carries T_cn_cnm1, both carry cam_overlaps and rostopic.
TEST_F(KalibrOut, ReadsKalibrsTwoCameraCamchainAsIs) {
  write("camchain.yaml",
        "cam0:\n"
        "  cam_overlaps: [1]\n"
        "  camera_model: pinhole\n"
        "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
        "  distortion_model: radtan\n"
        "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
        "  resolution: [752, 480]\n"
        "  rostopic: /cam0/image_raw\n"
        "cam1:\n"
        "  T_cn_cnm1:\n"
        "  - [0.9999972579033689, 0.002308696023428153, 0.000392566446131086, -0.1100738]\n"
        "  - [-0.002313997784964298, 0.9998980722982985, 0.014088663116060024, 0.000398663]\n"
        "  - [-0.00035999999222400007, -0.014089532881471155, 0.9999006727986474, -0.000853702]\n"
        "  - [0.0, 0.0, 0.0, 1.0]\n"
        "  cam_overlaps: [0]\n"
        "  camera_model: pinhole\n"
        "  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05]\n"
        "  distortion_model: radtan\n"
        "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"
        "  resolution: [752, 480]\n"
        "  rostopic: /cam1/image_raw\n");
  const std::vector<CamchainCamera> cameras = read_camchain_yaml(path("camchain.yaml"));
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "cam0");
  EXPECT_EQ(cameras[1].name, "cam1");
  EXPECT_FALSE(cameras[0].T_cn_cnm1.has_value());
  ASSERT_TRUE(cameras[1].T_cn_cnm1.has_value());
  EXPECT_EQ((*cameras[1].T_cn_cnm1)(0, 3), -0.1100738);
  EXPECT_EQ((*cameras[1].T_cn_cnm1)(1, 2), 0.014088663116060024);
  EXPECT_EQ(cameras[1].model->params()[2], 379.999);
  EXPECT_EQ(cameras[1].model->params()[7], -3.55590700e-05);
  EXPECT_EQ(cameras[0].cam_overlaps, std::vector<int>{1});
  EXPECT_EQ(cameras[1].rostopic, "/cam1/image_raw");
  // Written back and read again: the same numbers.
  write("again.yaml", camchain_yaml(cameras));
  const std::vector<CamchainCamera> again = read_camchain_yaml(path("again.yaml"));
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(*again[1].T_cn_cnm1, *cameras[1].T_cn_cnm1);
  EXPECT_EQ(again[1].model->params(), cameras[1].model->params());
  EXPECT_EQ(again[0].cam_overlaps, cameras[0].cam_overlaps);
}

}  // namespace
}  // namespace vic::test
