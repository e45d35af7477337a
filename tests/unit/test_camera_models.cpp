// Camera models: every model's Jacobians against finite differences (jacobian_check.hpp), round
// trips over the image and the sphere, the domain's bounds, and agreement with independent
// implementations (OpenCV's radtan and fisheye projections, the unified models' identities, closed-form
// roots of Hol 2010 eq. 11b, and eq. 12 written out literally).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "jacobian_check.hpp"
#include "models/camera.hpp"
#include "models/scaramuzza.hpp"

namespace vic {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d direction(double theta_deg) {  // at theta from the optical axis, in the x-z plane
  const double t = theta_deg * 3.14159265358979323846 / 180.0;
  return Eigen::Vector3d(std::sin(t), 0.0, std::cos(t));
}

struct CameraCase {
  std::string name;
  vic_camera_model type;
  std::vector<double> params;
  int width, height;
  bool every_pixel_unprojects;          // the whole image lies inside the model's domain
  std::vector<Eigen::Vector3d> outside;  // must be rejected by project()
  std::vector<Eigen::Vector3d> inside;   // near the domain's edge, must be accepted
  std::vector<Eigen::Vector2d> bad_pixels;  // no preimage: unproject() must fail
  std::vector<std::vector<double>> invalid_params;
};

void PrintTo(const CameraCase& c, std::ostream* os) { *os << c.name; }

std::vector<CameraCase> camera_cases() {
  const Eigen::Vector3d behind(0.0, 0.0, -1.0), origin(0.0, 0.0, 0.0);
  std::vector<CameraCase> c;
  // EuRoC cam0.
  c.push_back({"pinhole", VIC_CAMERA_PINHOLE, {458.654, 457.296, 367.215, 248.375}, 752, 480, true,
               {behind, origin, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.1, 0.1, -1e-9)},
               {Eigen::Vector3d(100.0, 0.0, 1.0)}, {},
               {{0.0, 457.0, 367.0, 248.0}, {458.0, -1.0, 367.0, 248.0}}});
  c.push_back({"pinhole_radtan", VIC_CAMERA_PINHOLE_RADTAN,
               {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752,
               480, true, {behind, origin, Eigen::Vector3d(1, 0, 0)}, {Eigen::Vector3d(1.0, 0.6, 1.0)}, {},
               {{458.0, 0.0, 367.0, 248.0, 0, 0, 0, 0}}});
  // k1 = -0.5: d(r (1 - 0.5 r^2))/dr = 1 - 1.5 r^2 vanishes at r^2 = 2/3, where m_d reaches 0.544.
  c.push_back({"pinhole_radtan_fold", VIC_CAMERA_PINHOLE_RADTAN, {400, 400, 320, 240, -0.5, 0.0, 0.0, 0.0}, 640,
               480, false, {behind, Eigen::Vector3d(0.9, 0, 1), Eigen::Vector3d(0, 0.82, 1)},
               {Eigen::Vector3d(0.8, 0, 1), Eigen::Vector3d(0, 0.81, 1)}, {Eigen::Vector2d(320 + 400 * 0.6, 240)},
               {}});
  // TUM-VI cam0's equidistant intrinsics; theta_d grows up to theta = pi/2 (radius ~297 px), so the
  // image corners (~360 px) have no preimage.
  c.push_back({"pinhole_equidistant", VIC_CAMERA_PINHOLE_EQUIDISTANT,
               {190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504, 0.0034823894022493434,
                0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182},
               512, 512, false, {behind, origin, Eigen::Vector3d(1, 0, 0)}, {Eigen::Vector3d(10, 0, 1)},
               {Eigen::Vector2d(254.93 + 300.0, 256.9), Eigen::Vector2d(0, 0)}, {{190.0, 190.0, 254.0, 256.0}}});
  // k1 = -0.3: d theta_d / d theta = 1 - 0.9 theta^2 vanishes at theta = 1.054 rad.
  c.push_back({"pinhole_equidistant_fold", VIC_CAMERA_PINHOLE_EQUIDISTANT, {300, 300, 320, 240, -0.3, 0, 0, 0}, 640,
               480, false, {Eigen::Vector3d(std::tan(1.1), 0, 1)}, {Eigen::Vector3d(std::tan(1.0), 0, 1)},
               {Eigen::Vector2d(320 + 300 * 0.8, 240)}, {}});
  // xi = 0.8 <= 1: domain Z / |p| > -0.8 (theta < 143.1 deg).
  c.push_back({"omni_radtan", VIC_CAMERA_OMNI_RADTAN, {0.8, 700, 690, 376, 240, -0.2, 0.03, 1e-4, -2e-4}, 752, 480,
               true, {behind, origin, direction(150)}, {direction(140)}, {},
               {{-0.1, 700, 690, 376, 240, 0, 0, 0, 0}, {0.8, 700, 0, 376, 240, 0, 0, 0, 0}}});
  // xi = 1.5 > 1: domain Z / |p| > -1/1.5 (theta < 131.8 deg); |m| <= 0.894 there (447 px).
  c.push_back({"omni", VIC_CAMERA_OMNI, {1.5, 500, 500, 320, 240}, 640, 480, true, {behind, direction(135)},
               {direction(125)}, {Eigen::Vector2d(320 + 475, 240)}, {{1.5, -500, 500, 320, 240}}});
  // w1 = 0.41 / 0.59, w2 = (w1 - 0.2) / sqrt(2 w1 (-0.2) + 1.04) = 0.5669: theta < 124.5 deg.
  c.push_back({"ds", VIC_CAMERA_DS, {-0.2, 0.59, 156, 155, 254, 256}, 512, 512, true, {behind, origin, direction(130)},
               {direction(120)}, {Eigen::Vector2d(254 + 156 * 2.4, 256)},
               {{-1.0, 0.59, 156, 155, 254, 256}, {-0.2, 1.2, 156, 155, 254, 256}, {-0.2, 0.59, 156, 0, 254, 256}}});
  // w = 0.4 / 0.6: Z > -w sqrt(1.1 X^2 + Z^2): 130 deg is inside (-0.643 > -0.686), 135 deg outside
  // (-0.707 < -0.683).
  // The domain's image is the ellipse r2 <= 1 / ((2 alpha - 1) beta) = 4.55 (|m| < 2.13, 405 px, beyond the
  // image corners at 362 px).
  c.push_back({"eucm", VIC_CAMERA_EUCM, {0.6, 1.1, 190, 189, 254, 256}, 512, 512, true, {behind, origin, direction(135)},
               {direction(130)}, {Eigen::Vector2d(254 + 190 * 2.2, 256)},
               {{-0.1, 1.1, 190, 189, 254, 256}, {0.6, 0.0, 190, 189, 254, 256}}});
  // f(rho) = 300 - 2.5e-3 rho^2 + 1e-6 rho^3 - 1e-9 rho^4; rho_max = the image's corner radius 400.5,
  // where f = -62.5: rays up to 98.9 deg from the axis.
  c.push_back({"scaramuzza", VIC_CAMERA_SCARAMUZZA, {1.0, 0.002, 1.001, 320.3, 240.2, 300, 0, -2.5e-3, 1e-6, -1e-9},
               640, 480, true, {behind, origin, direction(100)}, {direction(95)}, {Eigen::Vector2d(-50, -50)},
               {{1.0, 0.002, 1.001, 320.3, 240.2, -300, 0, -2.5e-3}, {0.0, 0.002, 1.001, 320.3, 240.2, 300, 0},
                {1.0, 0.002, 1.001, 320.3, 240.2, 300}}});
  // Hol 2010's form with a_1 != 0, a narrow lens: f(rho) = 380 + 0.05 rho - 4e-4 rho^2; the image corner
  // (radius 372) sees 47 deg off the axis.
  c.push_back({"scaramuzza_linear_term", VIC_CAMERA_SCARAMUZZA, {1.2, 0.0, 1.2, 376.1, 239.7, 380, 0.05, -4e-4}, 752,
               480, true, {behind, Eigen::Vector3d(1, 0, 0.1)}, {Eigen::Vector3d(0.9, 0.5, 1)},
               {Eigen::Vector2d(-100, 239.7)}, {}});
  return c;
}

std::unique_ptr<CameraModel> make(const CameraCase& c) { return make_camera(c.type, c.params, c.width, c.height); }

// Points in front of every model: pixels across the image unprojected to two depths.
std::vector<Eigen::Vector3d> sample_points(const CameraModel& cam) {
  std::vector<Eigen::Vector3d> points;
  for (const double fy : {0.02, 0.25, 0.5, 0.75, 0.98}) {
    for (const double fx : {0.02, 0.2, 0.4, 0.6, 0.8, 0.98}) {
      const Eigen::Vector2d uv(fx * (cam.width() - 1), fy * (cam.height() - 1));
      Eigen::Vector3d bearing;
      if (!cam.unproject(uv, &bearing)) continue;
      for (const double depth : {0.4, 2.5}) points.push_back(depth * bearing);
    }
  }
  return points;
}

class CameraModelTest : public ::testing::TestWithParam<CameraCase> {};

TEST_P(CameraModelTest, NamesAndParameterSplit) {
  const CameraCase& c = GetParam();
  const auto cam = make(c);
  EXPECT_EQ(cam->type(), c.type);
  EXPECT_EQ(cam->num_params(), static_cast<int>(c.params.size()));
  EXPECT_EQ(cam->width(), c.width);
  EXPECT_EQ(cam->height(), c.height);
  // The camchain split (intrinsics, distortion_coeffs) builds the same model.
  const std::vector<double> intrinsics(c.params.begin(), c.params.begin() + cam->num_intrinsics());
  const std::vector<double> distortion(c.params.begin() + cam->num_intrinsics(), c.params.end());
  const auto by_name = make_camera(cam->camera_model_name(), cam->distortion_model_name(), intrinsics, distortion,
                                   c.width, c.height);
  EXPECT_EQ(by_name->type(), c.type);
  EXPECT_EQ(by_name->params(), cam->params());
  const auto copy = cam->clone();
  EXPECT_EQ(copy->params(), cam->params());
  EXPECT_EQ(copy->type(), c.type);
}

TEST_P(CameraModelTest, PointJacobianMatchesFiniteDifferences) {
  const auto cam = make(GetParam());
  std::vector<Eigen::Vector3d> points = sample_points(*cam);
  ASSERT_GE(points.size(), 10u);
  // Near the domain's edge too, where the pixel is still of use (within an image's size of the image).
  const CameraCase& c = GetParam();
  for (const Eigen::Vector3d& p : c.inside) {
    Eigen::Vector2d uv;
    if (cam->project(p, &uv) && uv.x() > -c.width && uv.x() < 2.0 * c.width && uv.y() > -c.height &&
        uv.y() < 2.0 * c.height) {
      points.push_back(p);
    }
  }
  for (const Eigen::Vector3d& p0 : points) {
    Eigen::Vector2d uv;
    Matrix23d J;
    ASSERT_TRUE(cam->project(p0, &uv, &J)) << p0.transpose();
    const auto f = [&](const Eigen::Vector3d& p) {
      Eigen::Vector2d y;
      return cam->project(p, &y) ? y : Eigen::Vector2d(kNaN, kNaN);
    };
    EXPECT_TRUE(test::jacobian_near(f, p0, J, 1e-6)) << "p_C = " << p0.transpose();
  }
}

TEST_P(CameraModelTest, ParameterJacobianMatchesFiniteDifferences) {
  const auto cam = make(GetParam());
  const Eigen::VectorXd params0 = cam->params();
  // Perturb each parameter relative to its size (a polynomial's a_4 is 1e-9, a focal length 500).
  Eigen::VectorXd scale = params0.cwiseAbs();
  for (Eigen::Index i = 0; i < scale.size(); ++i) {
    if (scale[i] == 0.0) scale[i] = 1e-3;
  }
  const auto plus = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& d) -> Eigen::VectorXd {
    return p + scale.cwiseProduct(d);
  };
  for (const Eigen::Vector3d& p_C : sample_points(*cam)) {
    Eigen::Vector2d uv;
    Matrix2Xd J;
    ASSERT_TRUE(cam->project(p_C, &uv, nullptr, &J));
    ASSERT_EQ(J.cols(), cam->num_params());
    const auto f = [&](const Eigen::VectorXd& params) {
      const auto perturbed = cam->clone();
      perturbed->set_params(params);
      Eigen::Vector2d y;
      return perturbed->project(p_C, &y) ? y : Eigen::Vector2d(kNaN, kNaN);
    };
    const Eigen::MatrixXd J_scaled = J * scale.asDiagonal();
    EXPECT_TRUE(test::jacobian_near_manifold(f, params0, plus, J_scaled, 1e-6)) << "p_C = " << p_C.transpose();
  }
}

TEST_P(CameraModelTest, JacobianOutputsAreConsistentAndReuseStorage) {
  const auto cam = make(GetParam());
  const Eigen::Vector3d p = sample_points(*cam).front();
  Eigen::Vector2d uv_plain, uv_jac;
  ASSERT_TRUE(cam->project(p, &uv_plain));
  Matrix23d J_p;
  Matrix2Xd J_params(2, cam->num_params());
  const double* storage = J_params.data();
  ASSERT_TRUE(cam->project(p, &uv_jac, &J_p, &J_params));
  EXPECT_EQ(uv_plain, uv_jac);  // bit for bit, with or without Jacobians
  EXPECT_EQ(J_params.data(), storage);  // the right size is not reallocated
  Matrix2Xd J_only_params;
  Eigen::Vector2d uv_params;
  ASSERT_TRUE(cam->project(p, &uv_params, nullptr, &J_only_params));
  EXPECT_EQ(J_only_params, J_params);
}

TEST_P(CameraModelTest, PixelRoundTripOverTheImage) {
  const CameraCase& c = GetParam();
  const auto cam = make(c);
  int tried = 0, unprojected = 0;
  for (int v = 0; v < c.height; v += 7) {
    for (int u = 0; u < c.width; u += 7) {
      const Eigen::Vector2d uv(u, v);
      ++tried;
      Eigen::Vector3d bearing;
      if (!cam->unproject(uv, &bearing)) {
        EXPECT_FALSE(c.every_pixel_unprojects) << "pixel " << uv.transpose();
        continue;
      }
      ++unprojected;
      EXPECT_NEAR(bearing.norm(), 1.0, 1e-14);
      Eigen::Vector2d back;
      ASSERT_TRUE(cam->project(bearing, &back)) << "pixel " << uv.transpose();
      EXPECT_LT((back - uv).norm(), 1e-9) << "pixel " << uv.transpose();
      ASSERT_TRUE(cam->project(3.7 * bearing, &back));
      EXPECT_LT((back - uv).norm(), 1e-9) << "pixel " << uv.transpose();
    }
  }
  EXPECT_GT(unprojected, tried / 4);
}

TEST_P(CameraModelTest, SphereRoundTripInsideTheDomain) {
  // Every accepted direction whose pixel lands near the image comes back: the domain is where the
  // projection is one-to-one.
  const CameraCase& c = GetParam();
  const auto cam = make(c);
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    Eigen::Vector2d uv;
    if (!cam->project(d, &uv)) continue;
    if (uv.x() < -c.width || uv.x() > 2.0 * c.width || uv.y() < -c.height || uv.y() > 2.0 * c.height) continue;
    ++accepted;
    Eigen::Vector3d back;
    ASSERT_TRUE(cam->unproject(uv, &back)) << "direction " << d.transpose() << " pixel " << uv.transpose();
    EXPECT_LT((back - d).norm(), 1e-8) << "direction " << d.transpose() << " pixel " << uv.transpose();
  }
  EXPECT_GT(accepted, 100);
}

TEST_P(CameraModelTest, OutsideTheDomainIsRejected) {
  const CameraCase& c = GetParam();
  const auto cam = make(c);
  Eigen::Vector2d uv;
  Matrix23d J;
  Matrix2Xd J_params;
  for (const Eigen::Vector3d& p : c.outside) {
    EXPECT_FALSE(cam->project(p, &uv)) << "p_C = " << p.transpose();
    EXPECT_FALSE(cam->project(p, &uv, &J, &J_params)) << "p_C = " << p.transpose();
  }
  for (const Eigen::Vector3d& p : c.inside) EXPECT_TRUE(cam->project(p, &uv)) << "p_C = " << p.transpose();
  EXPECT_FALSE(cam->project(Eigen::Vector3d(kNaN, 0.0, 1.0), &uv));
  Eigen::Vector3d bearing;
  for (const Eigen::Vector2d& px : c.bad_pixels) EXPECT_FALSE(cam->unproject(px, &bearing)) << px.transpose();
}

vic_status status_of_make(vic_camera_model type, const std::vector<double>& params, int width, int height) {
  try {
    make_camera(type, params, width, height);
  } catch (const Error& e) {
    return e.status();
  }
  return VIC_OK;
}

TEST_P(CameraModelTest, InvalidParametersAreRejected) {
  const CameraCase& c = GetParam();
  EXPECT_EQ(status_of_make(c.type, c.params, c.width, c.height), VIC_OK);
  EXPECT_EQ(status_of_make(c.type, c.params, 0, c.height), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(status_of_make(c.type, c.params, c.width, -1), VIC_ERROR_BAD_INPUT);
  // One parameter short (a Scaramuzza polynomial may have any degree >= 1: keep one coefficient).
  std::vector<double> wrong_count = c.params;
  wrong_count.resize(c.type == VIC_CAMERA_SCARAMUZZA ? 6 : c.params.size() - 1);
  EXPECT_EQ(status_of_make(c.type, wrong_count, c.width, c.height), VIC_ERROR_BAD_INPUT);
  std::vector<double> not_finite = c.params;
  not_finite[2] = kNaN;
  EXPECT_EQ(status_of_make(c.type, not_finite, c.width, c.height), VIC_ERROR_BAD_INPUT);
  for (const std::vector<double>& p : c.invalid_params) {
    EXPECT_EQ(status_of_make(c.type, p, c.width, c.height), VIC_ERROR_BAD_INPUT) << ::testing::PrintToString(p);
  }
  const auto cam = make(c);
  EXPECT_THROW(cam->set_params(Eigen::VectorXd::Ones(cam->num_params() + 1)), Error);
  Eigen::VectorXd bad = cam->params();
  bad[2] = kNaN;
  EXPECT_THROW(cam->set_params(bad), Error);
  EXPECT_EQ(cam->params()[2], c.params[2]);  // a rejected set_params leaves the model unchanged
}

INSTANTIATE_TEST_SUITE_P(Camera, CameraModelTest, ::testing::ValuesIn(camera_cases()),
                         [](const ::testing::TestParamInfo<CameraCase>& info) { return info.param.name; });

// ---- Independent implementations ----------------------------------------------------------------

std::vector<cv::Point3d> cv_points(const std::vector<Eigen::Vector3d>& points) {
  std::vector<cv::Point3d> out;
  for (const Eigen::Vector3d& p : points) out.emplace_back(p.x(), p.y(), p.z());
  return out;
}

TEST(CameraModels, PinholeRadtanMatchesOpenCv) {
  const std::vector<double> params = {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359,
                                      1.76187114e-05};
  const auto cam = make_camera(VIC_CAMERA_PINHOLE_RADTAN, params, 752, 480);
  const std::vector<Eigen::Vector3d> points = sample_points(*cam);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << params[0], 0, params[2], 0, params[1], params[3], 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << params[4], params[5], params[6], params[7]);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(cv_points(points), cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam->project(points[i], &uv));
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

TEST(CameraModels, PinholeEquidistantMatchesOpenCvFisheye) {
  const std::vector<double> params = {190.978, 190.973, 254.932, 256.897, 0.00348, 0.000715, -0.00205, 0.000203};
  const auto cam = make_camera(VIC_CAMERA_PINHOLE_EQUIDISTANT, params, 512, 512);
  std::vector<Eigen::Vector3d> points = sample_points(*cam);
  points.push_back(Eigen::Vector3d(10.0, 3.0, 1.0));  // 84 deg off the axis
  const cv::Matx33d K(params[0], 0, params[2], 0, params[1], params[3], 0, 0, 1);
  const cv::Vec4d D(params[4], params[5], params[6], params[7]);
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(cv_points(points), expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam->project(points[i], &uv));
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

TEST(CameraModels, OmniRadtanIsOpenCvRadtanOfTheShiftedPoint) {
  // Mei: m = (X, Y) / (Z + xi |p|), i.e. the pinhole projection of (X, Y, Z + xi |p|).
  const std::vector<double> params = {0.8, 700, 690, 376, 240, -0.2, 0.03, 1e-4, -2e-4};
  const auto cam = make_camera(VIC_CAMERA_OMNI_RADTAN, params, 752, 480);
  const std::vector<Eigen::Vector3d> points = sample_points(*cam);
  std::vector<Eigen::Vector3d> shifted;
  for (const Eigen::Vector3d& p : points) shifted.push_back(p + Eigen::Vector3d(0, 0, params[0] * p.norm()));
  const cv::Mat K = (cv::Mat_<double>(3, 3) << params[1], 0, params[3], 0, params[2], params[4], 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << params[5], params[6], params[7], params[8]);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(cv_points(shifted), cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam->project(points[i], &uv));
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

TEST(CameraModels, UnifiedModelsAgree) {
  // EUCM with beta = 1 is the unified model: alpha |p| + (1 - alpha) Z = (1 - alpha)(Z + xi |p|) with
  // xi = alpha / (1 - alpha), i.e. omni with focal lengths f / (1 - alpha). Double sphere with xi = 0
  // is the same unified model.
  const double alpha = 0.6, fu = 300, fv = 310, cu = 320, cv = 240;
  const double xi = alpha / (1 - alpha);
  const auto eucm = make_camera(VIC_CAMERA_EUCM, {alpha, 1.0, fu, fv, cu, cv}, 640, 480);
  const auto ds = make_camera(VIC_CAMERA_DS, {0.0, alpha, fu, fv, cu, cv}, 640, 480);
  const auto omni = make_camera(VIC_CAMERA_OMNI, {xi, fu / (1 - alpha), fv / (1 - alpha), cu, cv}, 640, 480);
  std::vector<Eigen::Vector3d> points = sample_points(*omni);
  points.push_back(direction(120));
  for (const Eigen::Vector3d& p : points) {
    Eigen::Vector2d a, b, c;
    ASSERT_TRUE(eucm->project(p, &a));
    ASSERT_TRUE(ds->project(p, &b));
    ASSERT_TRUE(omni->project(p, &c));
    EXPECT_LT((a - c).norm(), 1e-9) << p.transpose();
    EXPECT_LT((b - c).norm(), 1e-9) << p.transpose();
  }
  // The same domain edge: Z / |p| > -(1 - alpha) / alpha = -2/3 (131.8 deg).
  Eigen::Vector2d uv;
  EXPECT_TRUE(eucm->project(direction(131), &uv) && ds->project(direction(131), &uv) && omni->project(direction(131), &uv));
  EXPECT_FALSE(eucm->project(direction(132.5), &uv) || ds->project(direction(132.5), &uv) ||
               omni->project(direction(132.5), &uv));
}

TEST(CameraModels, ScaramuzzaLinearPolynomialIsPinhole) {
  // f(rho) = a_0: eq. 11b gives beta = a_0 r / Z, the pinhole model (eq. 9) with focal length a_0.
  const auto scaramuzza = make_camera(VIC_CAMERA_SCARAMUZZA, {1.0, 0.0, 1.0, 320.5, 240.5, 400.0, 0.0}, 640, 480);
  const auto pinhole = make_camera(VIC_CAMERA_PINHOLE, {400.0, 400.0, 320.5, 240.5}, 640, 480);
  for (const Eigen::Vector3d& p : sample_points(*pinhole)) {
    Eigen::Vector2d a, b;
    ASSERT_TRUE(scaramuzza->project(p, &a));
    ASSERT_TRUE(pinhole->project(p, &b));
    EXPECT_LT((a - b).norm(), 1e-9);
  }
  Eigen::Vector2d uv;
  ASSERT_TRUE(scaramuzza->project(Eigen::Vector3d(0, 0, 2), &uv));  // on the axis (r = 0)
  EXPECT_EQ(uv, Eigen::Vector2d(320.5, 240.5));
}

TEST(CameraModels, ScaramuzzaRootMatchesClosedForm) {
  // f(rho) = a_0 + a_2 rho^2 with a_2 < 0: eq. 11b, a_2 beta^2 - (Z / r) beta + a_0 = 0, has one positive
  // root beta = 2 a_0 / (Z / r + sqrt((Z / r)^2 - 4 a_0 a_2)).
  const double a0 = 250.0, a2 = -1.5e-3;
  const auto cam = make_camera(VIC_CAMERA_SCARAMUZZA, {1.0, 0.0, 1.0, 0.0, 0.0, a0, 0.0, a2}, 1000, 1000);
  std::mt19937 rng(23);
  std::normal_distribution<double> g(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(g(rng), g(rng), g(rng));
    const double r = std::hypot(p.x(), p.y()), cot = p.z() / r;
    const double beta = 2.0 * a0 / (cot + std::sqrt(cot * cot - 4.0 * a0 * a2));
    Eigen::Vector2d uv;
    const bool ok = cam->project(p, &uv);
    const double rho_max = static_cast<const ScaramuzzaCamera&>(*cam).rho_max();
    if (beta < rho_max * (1 - 1e-9)) {
      ASSERT_TRUE(ok) << p.transpose();
      EXPECT_LT((uv - beta / r * Eigen::Vector2d(p.x(), p.y())).norm(), 1e-10 * beta);
      ++checked;
    } else if (beta > rho_max * (1 + 1e-9)) {
      EXPECT_FALSE(ok) << p.transpose();
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(CameraModels, ScaramuzzaEq12MatchesFiniteDifferences) {
  // Hol 2010 eq. 12 written out as printed, in analog coordinates (s_x = s_y = 1, s_theta = 0,
  // x0 = y0 = 0), against finite differences of the projection and against the model's Jacobian.
  const std::vector<double> a = {300, 0.02, -2.5e-3, 1e-6, -1e-9};
  std::vector<double> params = {1.0, 0.0, 1.0, 0.0, 0.0};
  params.insert(params.end(), a.begin(), a.end());
  const auto cam = make_camera(VIC_CAMERA_SCARAMUZZA, params, 800, 800);
  const std::vector<Eigen::Vector3d> points = {{0.3, -0.2, 1.0}, {1.0, 0.5, 0.2}, {-0.7, 0.9, -0.1},
                                                {1e-2, 2e-2, 1.0}, {0.2, 0.0, 3.0}};
  for (const Eigen::Vector3d& p : points) {
    Eigen::Vector2d uv;
    Matrix23d J_model;
    ASSERT_TRUE(cam->project(p, &uv, &J_model)) << p.transpose();
    const double X = p.x(), Y = p.y(), Z = p.z(), r = std::hypot(X, Y);
    const double beta = uv.norm();  // eq. 11a: |(u, v)| = beta
    double sum = 0.0;               // sum_i i a_i beta^(i-1)
    for (size_t i = 1; i < a.size(); ++i) sum += i * a[i] * std::pow(beta, static_cast<double>(i - 1));
    const double gamma = Z - r * sum;  // eq. 12b
    Eigen::Matrix<double, 2, 3> B;
    B << Y * Y, -X * Y, 0, -X * Y, X * X, 0;
    const Matrix23d J_eq12 = beta / (gamma * r * r * r) * Eigen::Vector2d(X, Y) * Eigen::RowVector3d(X * Z, Y * Z, -r * r) +
                             beta / (r * r * r) * B;  // eq. 12a
    const auto f = [&](const Eigen::Vector3d& x) {
      Eigen::Vector2d y;
      return cam->project(x, &y) ? y : Eigen::Vector2d(kNaN, kNaN);
    };
    EXPECT_TRUE(test::jacobian_near(f, p, J_eq12, 1e-6)) << p.transpose();
    EXPECT_LT((J_model - J_eq12).cwiseAbs().maxCoeff(), 1e-9 * J_eq12.cwiseAbs().maxCoeff()) << p.transpose();
  }
}

TEST(CameraModels, ScaramuzzaDomainStopsWhereTheMappingFolds) {
  // f(rho) = 100 + 1e-3 rho^2: f(rho) / rho = 100 / rho + 1e-3 rho stops decreasing where
  // f - rho f' = 100 - 1e-3 rho^2 vanishes, at rho = sqrt(1e5) = 316.23 (inside the image's radius of
  // 707 px), so rho_max is that root: the ray at 90 deg - atan(f(rho) / rho) = 57.7 deg is the widest.
  const auto cam = make_camera(VIC_CAMERA_SCARAMUZZA, {1.0, 0.0, 1.0, 500.0, 500.0, 100.0, 0.0, 1e-3}, 1000, 1000);
  const double rho_max = static_cast<const ScaramuzzaCamera&>(*cam).rho_max();
  EXPECT_NEAR(rho_max, std::sqrt(1e5), 1e-9);
  Eigen::Vector3d bearing;
  EXPECT_TRUE(cam->unproject(Eigen::Vector2d(500 + 0.999 * rho_max, 500), &bearing));
  EXPECT_FALSE(cam->unproject(Eigen::Vector2d(500 + 1.001 * rho_max, 500), &bearing));
  // cot(elevation) at the fold: f(rho_max) / rho_max = 2 sqrt(1e-3 * 100) = 0.6325; rays farther out are rejected.
  Eigen::Vector2d uv;
  EXPECT_TRUE(cam->project(Eigen::Vector3d(1.0, 0.0, 0.64), &uv));
  EXPECT_FALSE(cam->project(Eigen::Vector3d(1.0, 0.0, 0.625), &uv));
}

TEST(CameraModels, UnknownCamchainNamesAreRejected) {
  const std::vector<double> k = {458.654, 457.296, 367.215, 248.375};
  for (const auto& names : std::vector<std::pair<std::string, std::string>>{
           {"pinhole", "fov"}, {"kannala", "none"}, {"ds", "radtan"}, {"omni", "equidistant"}, {"scaramuzza", "none"}}) {
    try {
      make_camera(names.first, names.second, k, {}, 752, 480);
      ADD_FAILURE() << names.first << " / " << names.second << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
      EXPECT_NE(std::string(e.what()).find(names.first), std::string::npos) << e.what();
    }
  }
  // Wrong split of the same numbers.
  EXPECT_THROW(make_camera("pinhole", "radtan", {458.654, 457.296, 367.215}, {248.375, 0, 0, 0, 0}, 752, 480), Error);
  // Kalibr's "none" may also be left empty.
  EXPECT_EQ(make_camera("pinhole", "", k, {}, 752, 480)->type(), VIC_CAMERA_PINHOLE);
}

}  // namespace
}  // namespace vic
