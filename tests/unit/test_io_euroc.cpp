// EuRoC/ASL dataset folders: the real EuRoC imu_april sequence loads with the figures of its README,
// and load(write(d)) == d bit for bit, for the real data and for a synthetic two-camera dataset.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <set>

#include "euroc_reference.hpp"
#include "io/euroc.hpp"
#include "io/kalibr_yaml.hpp"
#include "test_io_util.hpp"

namespace vic::test {
namespace {

void expect_same_dataset(const Dataset& a, const Dataset& b) {
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (size_t i = 0; i < a.imu.size(); ++i) {
    ASSERT_EQ(a.imu[i].t_ns, b.imu[i].t_ns) << i;
    ASSERT_EQ(a.imu[i].gyro, b.imu[i].gyro) << i;
    ASSERT_EQ(a.imu[i].accel, b.imu[i].accel) << i;
  }
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    const CameraStream& ca = a.cameras[c];
    const CameraStream& cb = b.cameras[c];
    EXPECT_EQ(ca.name, cb.name);
    EXPECT_EQ(ca.model->type(), cb.model->type());
    EXPECT_EQ(ca.model->params(), cb.model->params());
    EXPECT_EQ(ca.model->width(), cb.model->width());
    EXPECT_EQ(ca.model->height(), cb.model->height());
    ASSERT_EQ(ca.images.size(), cb.images.size());
    for (size_t i = 0; i < ca.images.size(); ++i) {
      EXPECT_EQ(ca.images[i].t_ns, cb.images[i].t_ns);
      EXPECT_EQ(ca.images[i].filename, cb.images[i].filename);
    }
    ASSERT_EQ(ca.frames.size(), cb.frames.size());
    for (size_t f = 0; f < ca.frames.size(); ++f) {
      ASSERT_EQ(ca.frames[f].t_ns, cb.frames[f].t_ns);
      ASSERT_EQ(ca.frames[f].observations.size(), cb.frames[f].observations.size());
      for (size_t k = 0; k < ca.frames[f].observations.size(); ++k) {
        const Observation& oa = ca.frames[f].observations[k];
        const Observation& ob = cb.frames[f].observations[k];
        ASSERT_EQ(oa.point_id, ob.point_id);
        ASSERT_EQ(oa.uv, ob.uv);
        ASSERT_EQ(oa.p_T, ob.p_T);
      }
    }
  }
  ASSERT_EQ(a.has_target, b.has_target);
  if (a.has_target) {
    EXPECT_EQ(a.target.type, b.target.type);
    EXPECT_EQ(a.target.rows, b.target.rows);
    EXPECT_EQ(a.target.cols, b.target.cols);
    EXPECT_EQ(a.target.tag_size, b.target.tag_size);
    EXPECT_EQ(a.target.tag_spacing, b.target.tag_spacing);
    EXPECT_EQ(a.target.border_bits, b.target.border_bits);
    EXPECT_EQ(a.target.row_spacing, b.target.row_spacing);
    EXPECT_EQ(a.target.col_spacing, b.target.col_spacing);
  }
  ASSERT_EQ(a.has_imu_noise, b.has_imu_noise);
  if (a.has_imu_noise) {
    EXPECT_EQ(a.imu_noise.gyroscope_noise_density, b.imu_noise.gyroscope_noise_density);
    EXPECT_EQ(a.imu_noise.gyroscope_random_walk, b.imu_noise.gyroscope_random_walk);
    EXPECT_EQ(a.imu_noise.accelerometer_noise_density, b.imu_noise.accelerometer_noise_density);
    EXPECT_EQ(a.imu_noise.accelerometer_random_walk, b.imu_noise.accelerometer_random_walk);
    EXPECT_EQ(a.imu_noise.update_rate, b.imu_noise.update_rate);
  }
}

// Data rows (lines not starting with '#', not empty) and distinct first fields of a CSV file, counted
// with the standard library alone.
void count_rows(const std::string& path, size_t* rows, size_t* distinct_first_fields) {
  std::ifstream in(path);
  std::string line;
  std::set<std::string> first;
  *rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++*rows;
    first.insert(line.substr(0, line.find(',')));
  }
  *distinct_first_fields = first.size();
}

TEST(EurocRealData, LoadsWithTheReadmeFigures) {
  const std::string folder = euroc_dir();
  if (!fs::is_directory(folder)) GTEST_SKIP() << folder << " not found";
  const Dataset d = load_dataset(folder);

  // shared/data/README.md: 14374 IMU samples, 1439 frames (1416 with the target), 179524 corners.
  EXPECT_EQ(d.imu.size(), 14374u);
  ASSERT_EQ(d.cameras.size(), 1u);
  const CameraStream& cam0 = d.cameras[0];
  EXPECT_EQ(cam0.name, "cam0");
  EXPECT_EQ(cam0.images.size(), 1439u);
  EXPECT_EQ(cam0.frames.size(), 1416u);
  size_t corners = 0;
  for (const Frame& f : cam0.frames) corners += f.observations.size();
  EXPECT_EQ(corners, 179524u);

  // The same counts from the files by an independent reader.
  size_t rows = 0, stamps = 0;
  count_rows(folder + "/mav0/cam0/corners.csv", &rows, &stamps);
  EXPECT_EQ(corners, rows);
  EXPECT_EQ(cam0.frames.size(), stamps);
  count_rows(folder + "/mav0/imu0/data.csv", &rows, &stamps);
  EXPECT_EQ(d.imu.size(), rows);

  // EuRoC's published cam0 intrinsics (pinhole-radtan, 752x480).
  EXPECT_EQ(cam0.model->type(), VIC_CAMERA_PINHOLE_RADTAN);
  EXPECT_EQ(cam0.model->width(), 752);
  EXPECT_EQ(cam0.model->height(), 480);
  Eigen::VectorXd published(8);
  published << 458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05;
  EXPECT_EQ(cam0.model->params(), published);

  ASSERT_TRUE(d.has_target);
  EXPECT_EQ(d.target.type, VIC_TARGET_APRILGRID);
  EXPECT_EQ(d.target.rows, 6);
  EXPECT_EQ(d.target.cols, 6);
  EXPECT_EQ(d.target.tag_size, 0.088);
  EXPECT_EQ(d.target.tag_spacing, 0.3);
  EXPECT_EQ(d.target.border_bits, 2);

  ASSERT_TRUE(d.has_imu_noise);
  EXPECT_EQ(d.imu_noise.gyroscope_noise_density, 1.6968e-04);
  EXPECT_EQ(d.imu_noise.gyroscope_random_walk, 1.9393e-05);
  EXPECT_EQ(d.imu_noise.accelerometer_noise_density, 2.0e-3);
  EXPECT_EQ(d.imu_noise.accelerometer_random_walk, 3.0e-3);
  EXPECT_EQ(d.imu_noise.update_rate, 200.0);

  // First rows of the files, as `head` shows them.
  EXPECT_EQ(d.imu.front().t_ns, 1404733405747800064);
  EXPECT_EQ(d.imu.front().gyro, Eigen::Vector3d(0.014661, -0.028623, 0.125664));
  EXPECT_EQ(d.imu.front().accel, Eigen::Vector3d(9.365351, -0.335061, -3.277056));
  EXPECT_EQ(cam0.frames.front().t_ns, 1404733405732800000);
  EXPECT_EQ(cam0.frames.front().observations[1].point_id, 1);
  EXPECT_EQ(cam0.frames.front().observations[1].uv, Eigen::Vector2d(213.3339, 334.5095));
  EXPECT_EQ(cam0.frames.front().observations[1].p_T, Eigen::Vector3d(0.088, 0, 0));
  EXPECT_EQ(cam0.images[1].filename, "1404733405782799872.png");

  EXPECT_EQ(d.root, folder);
  EXPECT_EQ(cam0.folder, folder + "/mav0/cam0");
}

class EurocIo : public IoTest {};

TEST_F(EurocIo, RealDataRoundTripsExactly) {
  const std::string folder = euroc_dir();
  if (!fs::is_directory(folder)) GTEST_SKIP() << folder << " not found";
  const Dataset original = load_dataset(folder);
  write_dataset(original, path("copy"));
  const Dataset copy = load_dataset(path("copy"));
  expect_same_dataset(original, copy);
  EXPECT_EQ(copy.root, path("copy"));
}

// Two cameras of different models, awkward doubles, images on one camera only, a checkerboard.
Dataset synthetic_dataset() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Dataset d;
  for (int i = 0; i < 500; ++i) {
    ImuSample s;
    s.t_ns = 1000000 + 5000000LL * i + (i % 3);
    s.gyro = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 3.0;
    s.accel = Eigen::Vector3d(unit(rng), unit(rng), 9.81 + unit(rng)) * (1.0 / 3.0 + 1e-17 * i);
    d.imu.push_back(s);
  }
  d.target = Target::checkerboard(6, 7, 0.028, 1.0 / 30.0);
  d.has_target = true;
  d.imu_noise = ImuNoise{1.0 / 3.0 * 1e-4, 2e-5, 2.5e-3, 3.1e-3, 400.0};
  d.has_imu_noise = true;

  const std::vector<double> equidistant = {460.1 / 3.0, 459.9, 320.0 + 1.0 / 7.0, 240.5, 0.01, -0.002, 1e-4, -3e-5};
  const std::vector<double> double_sphere = {-0.2, 0.6, 205.0, 206.0, 281.0, 183.0};
  d.cameras.resize(2);
  d.cameras[0].name = "cam0";
  d.cameras[0].model = make_camera(VIC_CAMERA_PINHOLE_EQUIDISTANT, equidistant, 640, 480);
  d.cameras[1].name = "cam1";
  d.cameras[1].model = make_camera(VIC_CAMERA_DS, double_sphere, 640, 400);
  for (int c = 0; c < 2; ++c) {
    CameraStream& stream = d.cameras[c];
    for (int f = 0; f < 40; ++f) {
      const int64_t t_ns = 2000000 + 50000000LL * f + c;
      if (c == 1) stream.images.push_back({t_ns, std::to_string(t_ns) + ".png"});
      if (f % 4 == 3) continue;  // frames without the target
      Frame frame;
      frame.t_ns = t_ns;
      for (int id = f % 5; id < d.target.num_points(); id += 3) {
        Observation o;
        o.point_id = id;
        o.uv = Eigen::Vector2d(300.0 + 299.0 * unit(rng), 190.0 + 189.0 * unit(rng));
        o.p_T = d.target.point(id);
        frame.observations.push_back(o);
      }
      stream.frames.push_back(std::move(frame));
    }
  }
  return d;
}

TEST_F(EurocIo, SyntheticDatasetRoundTripsExactly) {
  const Dataset original = synthetic_dataset();
  write_dataset(original, path("synthetic"));
  EXPECT_TRUE(fs::exists(path("synthetic/mav0/cam1/data.csv")));
  EXPECT_FALSE(fs::exists(path("synthetic/mav0/cam0/data.csv")));
  const Dataset copy = load_dataset(path("synthetic"));
  expect_same_dataset(original, copy);
  EXPECT_EQ(copy.cameras[1].folder, path("synthetic") + "/mav0/cam1");

  // Writing the loaded copy again gives the same bytes.
  write_dataset(copy, path("again"));
  for (const char* file : {"mav0/imu0/data.csv", "mav0/cam0/corners.csv", "mav0/cam1/corners.csv",
                           "mav0/cam1/data.csv", "camchain.yaml", "imu.yaml", "target.yaml"}) {
    std::ifstream a(path(std::string("synthetic/") + file)), b(path(std::string("again/") + file));
    const std::string text_a((std::istreambuf_iterator<char>(a)), {}), text_b((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(text_a.empty()) << file;
    EXPECT_EQ(text_a, text_b) << file;
  }
}

TEST_F(EurocIo, WritingReplacesAnExistingDataset) {
  const Dataset original = synthetic_dataset();
  write_dataset(original, path("out"));
  Dataset shorter = original;
  shorter.imu.resize(10);
  write_dataset(shorter, path("out"));
  EXPECT_EQ(load_dataset(path("out")).imu.size(), 10u);
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST_F(EurocIo, WriteRefusesDatasetsThatWouldNotLoadBack) {
  Dataset no_camera = synthetic_dataset();
  no_camera.cameras.clear();
  expect_bad_input([&] { write_dataset(no_camera, path("a")); }, path("a") + ": ", "no camera");

  Dataset misnamed = synthetic_dataset();
  misnamed.cameras[1].name = "left";
  expect_bad_input([&] { write_dataset(misnamed, path("b")); }, path("b") + ": ", "'left'");

  Dataset not_finite = synthetic_dataset();
  not_finite.imu[7].accel.y() = std::nan("");
  expect_bad_input([&] { write_dataset(not_finite, path("c")); }, path("c/mav0/imu0/data.csv") + ": ", "non-finite");

  Dataset unordered = synthetic_dataset();
  std::swap(unordered.cameras[0].frames[2], unordered.cameras[0].frames[3]);
  expect_bad_input([&] { write_dataset(unordered, path("d")); }, path("d/mav0/cam0/corners.csv") + ": ",
                   "not strictly increasing");

  Dataset frame_without_image = synthetic_dataset();
  frame_without_image.cameras[1].frames[0].t_ns += 1;
  expect_bad_input([&] { write_dataset(frame_without_image, path("e")); }, path("e/mav0/cam1/corners.csv") + ": ",
                   "has no image");

  Dataset off_target = synthetic_dataset();
  off_target.cameras[0].frames[1].observations[0].p_T.x() += 0.01;
  expect_bad_input([&] { write_dataset(off_target, path("f")); }, path("f/mav0/cam0/corners.csv") + ": ",
                   "the target geometry puts it at");

  Dataset repeated_id = synthetic_dataset();
  repeated_id.cameras[0].frames[1].observations[1] = repeated_id.cameras[0].frames[1].observations[0];
  expect_bad_input([&] { write_dataset(repeated_id, path("g")); }, path("g/mav0/cam0/corners.csv") + ": ",
                   "appears twice");

  Dataset degrees = synthetic_dataset();
  degrees.imu[3].gyro.z() = 90.0;
  expect_bad_input([&] { write_dataset(degrees, path("h")); }, path("h/mav0/imu0/data.csv") + ": ", "deg/s");

  for (const char* folder : {"a", "b", "c", "d", "e", "f", "g", "h"}) EXPECT_FALSE(fs::exists(path(folder))) << folder;
}

TEST_F(EurocIo, WriteIntoAnImpossibleFolderIsAnIoError) {
  write("a_file", "x");
  try {
    write_dataset(synthetic_dataset(), path("a_file/dataset"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_IO) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path("a_file/dataset"), 0), 0u) << e.what();
  }
}

TEST_F(EurocIo, OverridesReplaceTheFoldersKalibrFiles) {
  MinimalDataset d;
  const std::string folder = write_minimal(d);
  const std::string imu = write("kalibr/my-imu.yaml",
                                "accelerometer_noise_density: 0.1\naccelerometer_random_walk: 0.2\n"
                                "gyroscope_noise_density: 0.3\ngyroscope_random_walk: 0.4\nupdate_rate: 100\n");
  const std::string target = write("kalibr/my-target.yaml", "target_type: aprilgrid\ntagCols: 2\ntagRows: 2\n"
                                                            "tagSize: 0.1\ntagSpacing: 0.3\ntagBorderBits: 1\n");
  const std::string camchain = write("kalibr/my-camchain.yaml",
                                     "cam0:\n  camera_model: pinhole\n  intrinsics: [400, 401, 376, 240]\n"
                                     "  distortion_model: none\n  resolution: [752, 480]\n");
  fs::remove(path("camchain.yaml"));
  const Dataset loaded = load_dataset(folder, DatasetFiles{camchain, imu, target});
  EXPECT_EQ(loaded.imu_noise.accelerometer_noise_density, 0.1);
  EXPECT_EQ(loaded.imu_noise.update_rate, 100.0);
  EXPECT_EQ(loaded.target.border_bits, 1);
  EXPECT_EQ(loaded.cameras[0].model->type(), VIC_CAMERA_PINHOLE);
  EXPECT_EQ(loaded.cameras[0].model->params(), Eigen::Vector4d(400, 401, 376, 240));
}

TEST_F(EurocIo, ImuAndTargetYamlMayBeAbsent) {
  MinimalDataset d;
  // Without target.yaml the positions are not checked against a geometry.
  d.corners_csv += "1009000000,99,130.5,230.25,5,6,0\n";
  const std::string folder = write_minimal(d);
  fs::remove(path("imu.yaml"));
  fs::remove(path("target.yaml"));
  const Dataset loaded = load_dataset(folder);
  EXPECT_FALSE(loaded.has_imu_noise);
  EXPECT_FALSE(loaded.has_target);
  ASSERT_EQ(loaded.cameras[0].frames.size(), 3u);
  EXPECT_EQ(loaded.cameras[0].frames[2].observations[0].point_id, 99);
}

TEST_F(EurocIo, ToleratesCrLfSpacesPlusSignsAndTrailingEmptyLines) {
  MinimalDataset d;
  d.imu_csv = "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\r\n"
              "1000000000, 0.01 ,-0.02,\t0.03,+9.8,0.1,-0.2\r\n"
              "1005000000,0.02,-0.02,0.03,9.7,0.1,-2e-1\r\n"
              "\r\n"
              "   \n";
  const Dataset loaded = load_dataset(write_minimal(d));
  ASSERT_EQ(loaded.imu.size(), 2u);
  EXPECT_EQ(loaded.imu[0].gyro, Eigen::Vector3d(0.01, -0.02, 0.03));
  EXPECT_EQ(loaded.imu[0].accel, Eigen::Vector3d(9.8, 0.1, -0.2));
  EXPECT_EQ(loaded.imu[1].accel.z(), -0.2);
}

TEST_F(EurocIo, CamchainImucamFromKalibrLoads) {
  // The keys kalibr_calibrate_imu_camera writes, in its order, for two cameras.
  const std::string camchain = write(
      "camchain-imucam.yaml",
      "cam0:\n"
      "  T_cam_imu:\n"
      "  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.0658226905748]\n"
      "  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.0207370365842]\n"
      "  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.00805346111064]\n"
      "  - [0.0, 0.0, 0.0, 1.0]\n"
      "  cam_overlaps: [1]\n"
      "  camera_model: pinhole\n"
      "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
      "  distortion_model: radtan\n"
      "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
      "  resolution: [752, 480]\n"
      "  rostopic: /cam0/image_raw\n"
      "  timeshift_cam_imu: 5.6375620963e-05\n"
      "cam1:\n"
      "  T_cam_imu:\n"
      "  - [1.0, 0.0, 0.0, -0.1]\n"
      "  - [0.0, 1.0, 0.0, 0.0]\n"
      "  - [0.0, 0.0, 1.0, 0.0]\n"
      "  - [0.0, 0.0, 0.0, 1.0]\n"
      "  T_cn_cnm1:\n"
      "  - [1.0, 0.0, 0.0, -0.11]\n"
      "  - [0.0, 1.0, 0.0, 0.0]\n"
      "  - [0.0, 0.0, 1.0, 0.0]\n"
      "  - [0.0, 0.0, 0.0, 1.0]\n"
      "  cam_overlaps: [0]\n"
      "  camera_model: pinhole\n"
      "  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555e-05]\n"
      "  distortion_model: radtan\n"
      "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"
      "  resolution: [752, 480]\n"
      "  rostopic: /cam1/image_raw\n"
      "  timeshift_cam_imu: -1.0e-3\n");
  const std::vector<CamchainCamera> cameras = read_camchain_yaml(camchain);
  ASSERT_EQ(cameras.size(), 2u);
  ASSERT_TRUE(cameras[0].T_cam_imu.has_value());
  EXPECT_EQ((*cameras[0].T_cam_imu)(1, 0), -0.999880929698);
  EXPECT_EQ((*cameras[0].T_cam_imu)(2, 3), -0.00805346111064);
  EXPECT_EQ(cameras[0].timeshift_cam_imu, 5.6375620963e-05);
  EXPECT_FALSE(cameras[0].T_cn_cnm1.has_value());
  EXPECT_EQ(cameras[0].rostopic, "/cam0/image_raw");
  ASSERT_TRUE(cameras[1].T_cn_cnm1.has_value());
  EXPECT_EQ((*cameras[1].T_cn_cnm1)(0, 3), -0.11);
  EXPECT_EQ(cameras[1].timeshift_cam_imu, -1.0e-3);
  EXPECT_EQ(cameras[1].model->params()[2], 379.999);

  // ... and our camchain writer keeps every field.
  const std::string rewritten = write("rewritten.yaml", camchain_yaml(cameras));
  const std::vector<CamchainCamera> again = read_camchain_yaml(rewritten);
  ASSERT_EQ(again.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(again[c].name, cameras[c].name);
    EXPECT_EQ(again[c].model->params(), cameras[c].model->params());
    EXPECT_EQ(again[c].T_cam_imu, cameras[c].T_cam_imu);
    EXPECT_EQ(again[c].T_cn_cnm1, cameras[c].T_cn_cnm1);
    EXPECT_EQ(again[c].timeshift_cam_imu, cameras[c].timeshift_cam_imu);
    EXPECT_EQ(again[c].rostopic, cameras[c].rostopic);
  }
}

TEST_F(EurocIo, CamchainWithOpenCvYamlDirectiveAndNoDistortion) {
  // OpenVINS and OpenCV prefix Kalibr files with "%YAML:1.0"; distortion_model none may omit the coefficients.
  const std::string file = write("camchain.yaml",
                                 "%YAML:1.0\ncam0:\n  camera_model: pinhole\n  distortion_model: none\n"
                                 "  intrinsics: [400.5, 401, 376, 240]\n  resolution: [752, 480]\n");
  const std::vector<CamchainCamera> cameras = read_camchain_yaml(file);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].model->type(), VIC_CAMERA_PINHOLE);
  const std::string text = camchain_yaml(cameras);
  EXPECT_NE(text.find("distortion_coeffs: []"), std::string::npos) << text;
  const std::vector<CamchainCamera> again = read_camchain_yaml(write("again.yaml", text));
  EXPECT_EQ(again[0].model->params(), cameras[0].model->params());
}

TEST_F(EurocIo, KalibrYamlIsWrittenInKalibrsLayout) {
  const std::string imu = imu_yaml(ImuNoise{1.6968e-04, 1.9393e-05, 2.0e-3, 3.0e-3, 200.0});
  EXPECT_EQ(imu,
            "accelerometer_noise_density: 0.002\naccelerometer_random_walk: 0.003\n"
            "gyroscope_noise_density: 0.00016968\ngyroscope_random_walk: 1.9393e-05\nupdate_rate: 200.0\n");
  EXPECT_EQ(target_yaml(Target::aprilgrid(6, 6, 0.088, 0.3, 2)),
            "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\ntagBorderBits: 2\n");
  EXPECT_EQ(target_yaml(Target::checkerboard(6, 7, 0.028, 0.03)),
            "target_type: 'checkerboard'\ntargetCols: 7\ntargetRows: 6\nrowSpacingMeters: 0.028\n"
            "colSpacingMeters: 0.03\n");
  CamchainCamera cam0;
  cam0.name = "cam0";
  cam0.model = make_camera("pinhole", "radtan", {458.654, 457.296, 367.215, 248.375},
                           {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480);
  EXPECT_EQ(camchain_yaml({cam0}),
            "cam0:\n  camera_model: pinhole\n  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, "
            "1.76187114e-05]\n  distortion_model: radtan\n  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
            "  resolution: [752, 480]\n");
}

}  // namespace
}  // namespace vic::test
