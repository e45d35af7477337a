#include "diagnose/bias_walk_test.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/error.hpp"
#include "diagnose/distributions.hpp"
#include "diagnose/model_fit.hpp"

namespace vic {
namespace {

constexpr int kMaxDoublings = 10;        // s <= 2^10
constexpr int kParabolicRefinements = 2;

struct Point {
  double u = 0.0;
  double f = 0.0;
};

// The vertex of the parabola through a, b, c (a.u < b.u < c.u, b.f <= a.f, c.f), and its curvature.
void parabola(const Point& a, const Point& b, const Point& c, double* vertex, double* curvature) {
  const double d_ab = (b.f - a.f) / (b.u - a.u), d_bc = (c.f - b.f) / (c.u - b.u);
  *curvature = 2.0 * (d_bc - d_ab) / (c.u - a.u);
  *vertex = *curvature > 0.0 ? 0.5 * (a.u + b.u) - d_ab / *curvature : b.u;
  *vertex = std::clamp(*vertex, a.u, c.u);
}

}  // namespace

double bias_walk_marginal_objective(const CalibrationResult& fit, double log_scale) {
  const CostParts& c = fit.cost_parts;
  const double cost = c.visual_robust + c.gyro_white + c.accel_white + c.gyro_bias_walk + c.accel_bias_walk;
  const int walk_rows = c.gyro_bias_walk_rows + c.accel_bias_walk_rows;
  return cost + fit.log_det_information + 2.0 * walk_rows * log_scale;
}

EffectTest bias_instability_test(const Dataset& dataset, const DiagnosisModel& model, const CalibrationResult& fit) {
  if (model.has(Effect::kBiasInstability)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "bias_instability_test: the model already scales the walk");
  }
  ModelFitRequest request;
  request.pixel_sigma_px = fit.pixel_sigma_px;
  request.start = &fit;
  bool failed = false;
  auto eval = [&](double u) {
    if (u == 0.0) return Point{u, bias_walk_marginal_objective(fit_model(dataset, model, request), 0.0)};
    DiagnosisModel m = model;
    m.added.push_back(Effect::kBiasInstability);
    m.bias_walk_scale = std::exp(u);
    try {
      return Point{u, bias_walk_marginal_objective(fit_model(dataset, m, request), u)};
    } catch (const Error&) {  // a walk so loose that the fit fails: beyond the search
      failed = true;
      return Point{u, std::numeric_limits<double>::infinity()};
    }
  };

  EffectTest t;
  t.effect = Effect::kBiasInstability;
  t.method = "marginal-likelihood-ratio";
  t.dof = 1;
  const double h = std::log(2.0);
  std::vector<Point> pts{eval(0.0)};
  for (int k = 1; k <= kMaxDoublings; ++k) {
    pts.push_back(eval(k * h));
    if (failed || pts.back().f >= pts[k - 1].f) break;
  }
  const Point* best = &pts.front();
  for (const Point& p : pts) {
    if (p.f < best->f) best = &p;
  }
  double u_hat = best->u, curvature = 0.0;
  const size_t m = static_cast<size_t>(best - pts.data());
  if (m > 0 && m + 1 < pts.size() && std::isfinite(pts[m + 1].f)) {
    std::array<Point, 3> bracket{pts[m - 1], pts[m], pts[m + 1]};
    for (int r = 0; r <= kParabolicRefinements; ++r) {
      parabola(bracket[0], bracket[1], bracket[2], &u_hat, &curvature);
      if (r == kParabolicRefinements || !(curvature > 0.0) || u_hat == bracket[1].u) break;
      const Point p = eval(u_hat);
      if (!std::isfinite(p.f)) break;
      // Keep the three points that bracket the lowest f.
      if (p.u < bracket[1].u) {
        bracket = p.f < bracket[1].f ? std::array<Point, 3>{bracket[0], p, bracket[1]}
                                     : std::array<Point, 3>{p, bracket[1], bracket[2]};
      } else {
        bracket = p.f < bracket[1].f ? std::array<Point, 3>{bracket[1], p, bracket[2]}
                                     : std::array<Point, 3>{bracket[0], bracket[1], p};
      }
    }
    t.statistic = std::max(pts.front().f - bracket[1].f, 0.0);
  } else {
    t.statistic = std::max(pts.front().f - best->f, 0.0);
  }
  // Self & Liang 1987: half of chi-square(1) beyond the boundary.
  t.p_value = t.statistic > 0.0 ? 0.5 * chi_square_sf(t.statistic, 1.0) : 1.0;
  t.log_p_value = t.statistic > 0.0 ? std::log(0.5) + chi_square_log_sf(t.statistic, 1.0) : 0.0;
  const double s_hat = std::exp(u_hat);
  t.estimate = Eigen::VectorXd::Constant(1, s_hat);
  if (curvature > 0.0) t.sigma = Eigen::VectorXd::Constant(1, s_hat * std::sqrt(2.0 / curvature));
  return t;
}

}  // namespace vic
