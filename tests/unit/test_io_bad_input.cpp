// Every malformed dataset input gives vic::Error(VIC_ERROR_BAD_INPUT) with a one-line message that
// starts with the offending FILE:LINE. Each test breaks one thing in an otherwise valid dataset.
#include <gtest/gtest.h>

#include "io/euroc.hpp"
#include "test_io_util.hpp"

namespace vic::test {
namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class BadInput : public IoTest {
 protected:
  // Writes the minimal dataset with `d`'s changes and expects load_dataset to fail at
  // `file` (relative to the folder) and `line` (0: no line).
  void expect_load_fails(const MinimalDataset& d, const std::string& file, long line, const std::string& phrase = "") {
    const std::string folder = write_minimal(d);
    const std::string prefix = path(file) + (line > 0 ? ":" + std::to_string(line) + ": " : ": ");
    expect_bad_input([&] { load_dataset(folder); }, prefix, phrase);
  }
  MinimalDataset d;
};

TEST_F(BadInput, ValidBaselineLoads) {
  const Dataset dataset = load_dataset(write_minimal(d));
  EXPECT_EQ(dataset.imu.size(), 3u);
  ASSERT_EQ(dataset.cameras.size(), 1u);
  EXPECT_EQ(dataset.cameras[0].frames.size(), 2u);
}

// --- missing files and folders --------------------------------------------------------------------

TEST_F(BadInput, MissingFolder) {
  const std::string folder = path("no_such_dataset");
  expect_bad_input([&] { load_dataset(folder); }, folder + ": ", "no such folder");
}

TEST_F(BadInput, FolderIsAFile) {
  const std::string file = write("plain_file", "x");
  expect_bad_input([&] { load_dataset(file); }, file + ": ", "not a folder");
}

TEST_F(BadInput, MissingImuCsv) {
  const std::string folder = write_minimal(d);
  fs::remove(path("mav0/imu0/data.csv"));
  expect_bad_input([&] { load_dataset(folder); }, path("mav0/imu0/data.csv") + ": ", "no such file");
}

TEST_F(BadInput, MissingCamchain) {
  const std::string folder = write_minimal(d);
  fs::remove(path("camchain.yaml"));
  expect_bad_input([&] { load_dataset(folder); }, path("camchain.yaml") + ": ", "no such file");
}

TEST_F(BadInput, MissingOverrideFile) {
  const std::string folder = write_minimal(d);
  DatasetFiles files;
  files.imu = path("elsewhere/imu.yaml");
  expect_bad_input([&] { load_dataset(folder, files); }, files.imu + ": ", "no such file");
}

TEST_F(BadInput, MissingCameraFolder) {
  d.camchain += replaced(replaced(d.camchain, "cam0:", "cam1:"), "/cam0/", "/cam1/");
  expect_load_fails(d, "mav0/cam1", 0, "neither data.csv nor corners.csv");
}

TEST_F(BadInput, MissingImageWithoutCorners) {
  const std::string folder = write_minimal(d);
  fs::remove(path("mav0/cam0/corners.csv"));
  write("mav0/cam0/data.csv", "#timestamp [ns],filename\n1002000000,1002000000.png\n");
  expect_bad_input([&] { load_dataset(folder); }, path("mav0/cam0/data.csv") + ":2: ", "not found");
}

// --- YAML files -----------------------------------------------------------------------------------

TEST_F(BadInput, YamlSyntaxError) {
  d.camchain = replaced(d.camchain, "[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296");
  expect_load_fails(d, "camchain.yaml", 4, "YAML syntax error");
}

TEST_F(BadInput, EmptyCamchain) {
  d.camchain = "";
  expect_load_fails(d, "camchain.yaml", 1, "empty");
}

TEST_F(BadInput, CamchainWithoutCamera) {
  d.camchain = "foo: 1\n";
  expect_load_fails(d, "camchain.yaml", 1, "no camera");
}

TEST_F(BadInput, CamchainGapInCameraNumbers) {
  d.camchain += replaced(d.camchain, "cam0:", "cam2:");
  expect_load_fails(d, "camchain.yaml", 8, "cam1 is missing");
}

TEST_F(BadInput, CamchainMissingKey) {
  d.camchain = replaced(d.camchain, "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n", "");
  expect_load_fails(d, "camchain.yaml", 1, "missing key 'intrinsics'");
}

TEST_F(BadInput, CamchainDuplicateKey) {
  d.camchain += "  resolution: [640, 480]\n";
  expect_load_fails(d, "camchain.yaml", 8, "duplicate key");
}

TEST_F(BadInput, UnknownCameraModel) {
  d.camchain = replaced(d.camchain, "camera_model: pinhole", "camera_model: fisheye62");
  expect_load_fails(d, "camchain.yaml", 2, "fisheye62");
}

TEST_F(BadInput, UnknownDistortionModel) {
  d.camchain = replaced(d.camchain, "distortion_model: radtan", "distortion_model: fov");
  expect_load_fails(d, "camchain.yaml", 2, "fov");
}

TEST_F(BadInput, WrongNumberOfIntrinsics) {
  d.camchain = replaced(d.camchain, "[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296, 367.215]");
  expect_load_fails(d, "camchain.yaml", 2, "intrinsics");
}

TEST_F(BadInput, NonNumericIntrinsic) {
  d.camchain = replaced(d.camchain, "367.215", "abc");
  expect_load_fails(d, "camchain.yaml", 3, "cam0.intrinsics[2]: expected a finite number");
}

TEST_F(BadInput, NanIntrinsic) {
  d.camchain = replaced(d.camchain, "367.215", ".nan");
  expect_load_fails(d, "camchain.yaml", 3, "finite");
}

TEST_F(BadInput, NonPositiveResolution) {
  d.camchain = replaced(d.camchain, "[752, 480]", "[752, 0]");
  expect_load_fails(d, "camchain.yaml", 6, "must be positive");
}

TEST_F(BadInput, ResolutionWithOneValue) {
  d.camchain = replaced(d.camchain, "[752, 480]", "[752]");
  expect_load_fails(d, "camchain.yaml", 6, "[width, height]");
}

TEST_F(BadInput, TransformNotRigid) {
  d.camchain += "  T_cam_imu:\n  - [1, 0, 0, 0]\n  - [0, 2, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n";
  expect_load_fails(d, "camchain.yaml", 8, "not a rotation matrix");
}

TEST_F(BadInput, TransformWithShortRow) {
  d.camchain += "  T_cam_imu:\n  - [1, 0, 0, 0]\n  - [0, 1, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n";
  expect_load_fails(d, "camchain.yaml", 10, "expected 4 numbers");
}

TEST_F(BadInput, NonNumericTimeshift) {
  d.camchain += "  timeshift_cam_imu: soon\n";
  expect_load_fails(d, "camchain.yaml", 8, "timeshift_cam_imu");
}

TEST_F(BadInput, ImuYamlMissingKey) {
  d.imu_yaml = replaced(d.imu_yaml, "update_rate: 200.0\n", "");
  expect_load_fails(d, "imu.yaml", 1, "missing key 'update_rate'");
}

TEST_F(BadInput, ImuYamlNonPositiveNoiseDensity) {
  d.imu_yaml = replaced(d.imu_yaml, "gyroscope_noise_density: 1.6968e-04", "gyroscope_noise_density: -1.6968e-04");
  expect_load_fails(d, "imu.yaml", 4, "must be positive");
}

TEST_F(BadInput, ImuYamlZeroRandomWalk) {
  d.imu_yaml = replaced(d.imu_yaml, "accelerometer_random_walk: 3.0e-3", "accelerometer_random_walk: 0");
  expect_load_fails(d, "imu.yaml", 3, "must be positive");
}

TEST_F(BadInput, ImuYamlNonPositiveUpdateRate) {
  d.imu_yaml = replaced(d.imu_yaml, "update_rate: 200.0", "update_rate: 0.0");
  expect_load_fails(d, "imu.yaml", 6, "must be positive");
}

TEST_F(BadInput, ImuYamlInfiniteValue) {
  d.imu_yaml = replaced(d.imu_yaml, "update_rate: 200.0", "update_rate: .inf");
  expect_load_fails(d, "imu.yaml", 6, "finite");
}

TEST_F(BadInput, TargetYamlMissingKey) {
  d.target_yaml = replaced(d.target_yaml, "tagSize: 0.1\n", "");
  expect_load_fails(d, "target.yaml", 1, "missing key 'tagSize'");
}

TEST_F(BadInput, UnknownTargetType) {
  d.target_yaml = replaced(d.target_yaml, "'aprilgrid'", "'circlegrid'");
  expect_load_fails(d, "target.yaml", 1, "unknown target_type 'circlegrid'");
}

TEST_F(BadInput, NonPositiveTagSize) {
  d.target_yaml = replaced(d.target_yaml, "tagSize: 0.1", "tagSize: 0");
  expect_load_fails(d, "target.yaml", 4, "must be positive");
}

TEST_F(BadInput, NonPositiveTagRows) {
  d.target_yaml = replaced(d.target_yaml, "tagRows: 2", "tagRows: -2");
  expect_load_fails(d, "target.yaml", 3, "must be positive");
}

TEST_F(BadInput, NonIntegerTagCols) {
  d.target_yaml = replaced(d.target_yaml, "tagCols: 2", "tagCols: 2.5");
  expect_load_fails(d, "target.yaml", 2, "expected an integer");
}

TEST_F(BadInput, TagBorderBitsOutOfRange) {
  d.target_yaml += "tagBorderBits: 3\n";
  expect_load_fails(d, "target.yaml", 1, "tagBorderBits");
}

TEST_F(BadInput, CheckerboardNonPositiveSpacing) {
  d.target_yaml = "target_type: 'checkerboard'\ntargetCols: 7\ntargetRows: 6\nrowSpacingMeters: 0.028\n"
                  "colSpacingMeters: -0.028\n";
  d.corners_csv = "#timestamp [ns],point_id,u [px],v [px],x [m],y [m],z [m]\n";
  expect_load_fails(d, "target.yaml", 5, "must be positive");
}

// --- IMU CSV --------------------------------------------------------------------------------------

TEST_F(BadInput, ImuTruncatedRow) {
  d.imu_csv = replaced(d.imu_csv, "1005000000,0.02,-0.02,0.03,9.7,0.1,-0.2", "1005000000,0.02,-0.02,0.03,9.7");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "expected 7 columns");
}

TEST_F(BadInput, ImuTooManyColumns) {
  d.imu_csv = replaced(d.imu_csv, "9.7,0.1,-0.2", "9.7,0.1,-0.2,");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "got 8");
}

TEST_F(BadInput, ImuNonNumericField) {
  d.imu_csv = replaced(d.imu_csv, "9.6", "9.6x");
  expect_load_fails(d, "mav0/imu0/data.csv", 4, "a_RS_S_x: non-numeric value '9.6x'");
}

TEST_F(BadInput, ImuEmptyField) {
  d.imu_csv = replaced(d.imu_csv, "0.02,-0.02", "0.02,");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "w_RS_S_y: non-numeric value ''");
}

TEST_F(BadInput, ImuNan) {
  d.imu_csv = replaced(d.imu_csv, "0.03,9.7", "nan,9.7");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "not finite");
}

TEST_F(BadInput, ImuInf) {
  d.imu_csv = replaced(d.imu_csv, "9.8", "-inf");
  expect_load_fails(d, "mav0/imu0/data.csv", 2, "not finite");
}

TEST_F(BadInput, ImuHeaderWithoutHash) {
  d.imu_csv = replaced(d.imu_csv, "#timestamp", "timestamp");
  expect_load_fails(d, "mav0/imu0/data.csv", 1, "a header line must start with '#'");
}

TEST_F(BadInput, ImuTimestampsNotIncreasing) {
  d.imu_csv = replaced(d.imu_csv, "1010000000,", "1001000000,");
  expect_load_fails(d, "mav0/imu0/data.csv", 4, "must increase strictly");
}

TEST_F(BadInput, ImuDuplicateTimestamp) {
  d.imu_csv = replaced(d.imu_csv, "1010000000,", "1005000000,");
  expect_load_fails(d, "mav0/imu0/data.csv", 4, "duplicate timestamp 1005000000");
}

TEST_F(BadInput, ImuTimestampsInSeconds) {
  d.imu_csv = replaced(d.imu_csv, "1000000000,", "1404733405.7328,");
  expect_load_fails(d, "mav0/imu0/data.csv", 2, "timestamps look like seconds; expected int64 nanoseconds");
}

TEST_F(BadInput, ImuTimestampsInSecondsFromZero) {
  d.imu_csv = replaced(replaced(replaced(d.imu_csv, "1000000000,", "0.000,"), "1005000000,", "0.005,"), "1010000000,",
                       "0.010,");
  expect_load_fails(d, "mav0/imu0/data.csv", 2, "timestamps look like seconds; expected int64 nanoseconds");
}

TEST_F(BadInput, ImuTimestampNotAnInteger) {
  d.imu_csv = replaced(d.imu_csv, "1005000000,", "1.0050000005e18,");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "not an int64 nanosecond count");
}

TEST_F(BadInput, GyroInDegreesPerSecond) {
  d.imu_csv = replaced(d.imu_csv, "1005000000,0.02,-0.02,0.03", "1005000000,0.02,-57.3,0.03");
  expect_load_fails(d, "mav0/imu0/data.csv", 3, "gyro values look like deg/s; expected rad/s");
}

TEST_F(BadInput, EmptyImuFile) {
  d.imu_csv = "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
              "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  expect_load_fails(d, "mav0/imu0/data.csv", 1, "empty IMU file");
}

TEST_F(BadInput, ZeroByteImuFile) {
  d.imu_csv = "";
  expect_load_fails(d, "mav0/imu0/data.csv", 1, "empty IMU file");
}

TEST_F(BadInput, EmptyLineInsideData) {
  d.imu_csv = replaced(d.imu_csv, "\n1010000000", "\n\n1010000000");
  expect_load_fails(d, "mav0/imu0/data.csv", 4, "empty line inside the data");
}

// --- camera data.csv ------------------------------------------------------------------------------

TEST_F(BadInput, ImagesTimestampsNotIncreasing) {
  write("mav0/cam0/data.csv", "#timestamp [ns],filename\n1007000000,a.png\n1002000000,b.png\n");
  expect_load_fails(d, "mav0/cam0/data.csv", 3, "must increase strictly");
}

TEST_F(BadInput, ImagesTruncatedRow) {
  write("mav0/cam0/data.csv", "#timestamp [ns],filename\n1002000000,a.png\n1007000000\n");
  expect_load_fails(d, "mav0/cam0/data.csv", 3, "expected 2 columns");
}

TEST_F(BadInput, CornerFrameWithoutImage) {
  write("mav0/cam0/data.csv", "#timestamp [ns],filename\n1002000000,a.png\n1008000000,b.png\n");
  expect_load_fails(d, "mav0/cam0/corners.csv", 5, "frame 1007000000 has no image");
}

// --- corners.csv ----------------------------------------------------------------------------------

TEST_F(BadInput, CornersTruncatedRow) {
  d.corners_csv = replaced(d.corners_csv, "1002000000,5,110.5,210.25," + minimal_corner_position(5),
                           "1002000000,5,110.5,210.25,0.1");
  expect_load_fails(d, "mav0/cam0/corners.csv", 3, "expected 7 columns");
}

TEST_F(BadInput, CornersDecimalComma) {
  d.corners_csv = replaced(d.corners_csv, "110.5", "110,5");
  expect_load_fails(d, "mav0/cam0/corners.csv", 3, "expected 7 columns");
}

TEST_F(BadInput, CornersNonNumericPixel) {
  d.corners_csv = replaced(d.corners_csv, "210.25", "2l0.25");
  expect_load_fails(d, "mav0/cam0/corners.csv", 3, "v: non-numeric value '2l0.25'");
}

TEST_F(BadInput, CornersNonIntegerPointId) {
  d.corners_csv = replaced(d.corners_csv, "1002000000,5,", "1002000000,5.0,");
  expect_load_fails(d, "mav0/cam0/corners.csv", 3, "point_id");
}

TEST_F(BadInput, CornersNan) {
  d.corners_csv = replaced(d.corners_csv, "120.5", "NaN");
  expect_load_fails(d, "mav0/cam0/corners.csv", 4, "not finite");
}

TEST_F(BadInput, CornersTimestampsInSeconds) {
  d.corners_csv = replaced(d.corners_csv, "1007000000,0,", "1.007,0,");
  expect_load_fails(d, "mav0/cam0/corners.csv", 5, "timestamps look like seconds");
}

TEST_F(BadInput, CornersFrameNotContiguous) {
  d.corners_csv += "1002000000,3,130.5,230.25," + minimal_corner_position(3) + "\n";
  expect_load_fails(d, "mav0/cam0/corners.csv", 7, "not contiguous (the frame began on line 2)");
}

TEST_F(BadInput, CornersFramesDecreasing) {
  d.corners_csv += "1004000000,3,130.5,230.25," + minimal_corner_position(3) + "\n";
  expect_load_fails(d, "mav0/cam0/corners.csv", 7, "frames must be in increasing time");
}

TEST_F(BadInput, CornersSamePointTwiceInFrame) {
  d.corners_csv = replaced(d.corners_csv, "1002000000,15,120.5,220.25," + minimal_corner_position(15),
                           "1002000000,5,120.5,220.25," + minimal_corner_position(5));
  expect_load_fails(d, "mav0/cam0/corners.csv", 4, "point id 5 appears twice in frame 1002000000 (lines 3 and 4)");
}

TEST_F(BadInput, CornersPointIdNotOnTarget) {
  d.corners_csv = replaced(d.corners_csv, "1007000000,6,", "1007000000,16,");
  expect_load_fails(d, "mav0/cam0/corners.csv", 6, "point id 16 is not on the target");
}

TEST_F(BadInput, CornersNegativePointId) {
  d.corners_csv = replaced(d.corners_csv, "1007000000,6,", "1007000000,-1,");
  expect_load_fails(d, "mav0/cam0/corners.csv", 6, "negative");
}

TEST_F(BadInput, CornersPositionDisagreesWithTarget) {
  // Point 5 is at (0.1, 0.1, 0); the row claims the position of a 0.088 m grid's point 5.
  d.corners_csv = replaced(d.corners_csv, "1002000000,5,110.5,210.25," + minimal_corner_position(5),
                           "1002000000,5,110.5,210.25,0.088,0.088,0");
  expect_load_fails(d, "mav0/cam0/corners.csv", 3, "point id 5 has (x, y, z) = (0.088, 0.088, 0)");
}

TEST_F(BadInput, CornersOutsideImage) {
  d.corners_csv = replaced(d.corners_csv, "111.5,211.25", "111.5,480.5");
  expect_load_fails(d, "mav0/cam0/corners.csv", 6, "outside the 752x480 image");
}

}  // namespace
}  // namespace vic::test
