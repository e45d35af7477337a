// The project's one finite-difference harness for analytic Jacobians (header-only, gtest).
//
// API (namespace vic::test)
//
//   Vector input (x0 any Eigen column vector, fixed-size or dynamic):
//     ::testing::AssertionResult jacobian_near(f, x0, J_analytic, tol, options = {})
//     void expect_jacobian_near(f, x0, J_analytic, tol, options = {})   // EXPECT_TRUE of the above
//     Eigen::MatrixXd numerical_jacobian(f, x0, options = {})
//   f(x) may return a double or any Eigen vector or matrix (matrices are compared flattened,
//   column-major). Column j of the numerical Jacobian is the central difference
//     (f(x0 + h_j e_j) - f(x0 - h_j e_j)) / (2 h_j),   h_j = options.relative_step * max(1, |x0_j|).
//
//   Manifold input and/or output (e.g. a rotation perturbed as R Exp(d)):
//     ::testing::AssertionResult jacobian_near_manifold(f, x0, plus, J_analytic, tol, options = {},
//                                                       minus = VectorMinus())
//     void expect_jacobian_near_manifold(... same arguments ...)
//     Eigen::MatrixXd numerical_jacobian_manifold(f, x0, tangent_dim, plus, options = {}, minus = {})
//   x0 is of any type; plus(x0, dx) returns the perturbed input for a tangent vector
//   dx (Eigen::VectorXd of size J_analytic.cols()); minus(y, y0) returns the output difference as
//   an Eigen vector (VectorMinus: y - y0 flattened). Column j is
//     (minus(f(plus(x0, h e_j)), y0) - minus(f(plus(x0, -h e_j)), y0)) / (2 h),  h = options.manifold_step,
//   i.e. the Jacobian of minus(f(plus(x0, d)), f(x0)) at d = 0. Ready-made retractions:
//     So3PlusRight  (R, d) -> R Exp(d)        So3MinusRight  (R, R0) -> Log(R0^T R)
//     So3PlusLeft   (R, d) -> Exp(d) R        So3MinusLeft   (R, R0) -> Log(R R0^T)
//   For a state mixing a rotation with vectors, write a plus of your own from these pieces.
//
//   Comparison: entry (i, j) passes if |J_a(i,j) - J_n(i,j)| <= tol * max(|J_n(i,j)|, options.abs_floor),
//   i.e. a relative tolerance for entries larger than abs_floor and an absolute one below it. On
//   failure the message names the worst entry (row, column, analytic, numeric, normalised error),
//   the number of failing entries, and prints both matrices when they have at most 100 entries.
//   Shape mismatches and non-finite entries fail with their own message.
//
//   f must return a plain value (a double or an Eigen object), not an Eigen expression that refers to
//   its argument: give the lambda a return type or call .eval().
//
//   Typical use:
//     Eigen::Vector2d uv; Matrix23d J;
//     cam.project(p0, &uv, &J);
//     vic::test::expect_jacobian_near(
//         [&](const Eigen::Vector3d& p) { Eigen::Vector2d y; cam.project(p, &y); return y; }, p0, J, 1e-6);
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "math/so3.hpp"

namespace vic {
namespace test {

struct JacobianCheckOptions {
  // Vector inputs: h_j = relative_step * max(1, |x0_j|); cube root of machine epsilon by default,
  // which balances the central difference's truncation (h^2) and rounding (eps / h) errors.
  double relative_step = 6e-6;
  // Manifold inputs: the step along each tangent direction.
  double manifold_step = 6e-6;
  // Entries below this magnitude are compared with the absolute tolerance tol * abs_floor.
  double abs_floor = 1.0;
};

namespace detail {

// The value type an f returns, with Eigen expressions evaluated.
template <class T, class = void>
struct PlainOf {
  using type = T;
};
template <class T>
struct PlainOf<T, std::void_t<typename T::PlainObject>> {
  using type = typename T::PlainObject;
};

inline Eigen::VectorXd flatten(double y) { return Eigen::VectorXd::Constant(1, y); }

template <class Derived>
Eigen::VectorXd flatten(const Eigen::MatrixBase<Derived>& y) {
  Eigen::VectorXd v(y.size());
  Eigen::Map<Eigen::MatrixXd>(v.data(), y.rows(), y.cols()) = y;
  return v;
}

}  // namespace detail

// The default output difference: y - y0, flattened column-major.
struct VectorMinus {
  template <class Y>
  Eigen::VectorXd operator()(const Y& y, const Y& y0) const {
    return detail::flatten(y) - detail::flatten(y0);
  }
};

// Rotation retractions (right: R Exp(d); left: Exp(d) R) and their inverses.
struct So3PlusRight {
  Eigen::Matrix3d operator()(const Eigen::Matrix3d& R, const Eigen::VectorXd& d) const {
    return R * Exp(Eigen::Vector3d(d));
  }
};
struct So3PlusLeft {
  Eigen::Matrix3d operator()(const Eigen::Matrix3d& R, const Eigen::VectorXd& d) const {
    return Exp(Eigen::Vector3d(d)) * R;
  }
};
struct So3MinusRight {
  Eigen::VectorXd operator()(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R0) const {
    return Log(R0.transpose() * R);
  }
};
struct So3MinusLeft {
  Eigen::VectorXd operator()(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R0) const {
    return Log(R * R0.transpose());
  }
};

// Compares an analytic with a numerical Jacobian (criterion at the top of this file).
inline ::testing::AssertionResult compare_jacobians(const Eigen::MatrixXd& J_analytic,
                                                    const Eigen::MatrixXd& J_numeric, double tol,
                                                    const JacobianCheckOptions& options = {}) {
  if (J_analytic.rows() != J_numeric.rows() || J_analytic.cols() != J_numeric.cols()) {
    return ::testing::AssertionFailure() << "Jacobian shape: analytic " << J_analytic.rows() << "x"
                                         << J_analytic.cols() << ", numerical " << J_numeric.rows() << "x"
                                         << J_numeric.cols();
  }
  if (!J_analytic.allFinite() || !J_numeric.allFinite()) {
    return ::testing::AssertionFailure() << "Jacobian has non-finite entries\nanalytic:\n"
                                         << J_analytic << "\nnumerical:\n"
                                         << J_numeric;
  }
  double worst = 0.0;
  Eigen::Index worst_i = 0, worst_j = 0;
  int failing = 0;
  for (Eigen::Index j = 0; j < J_numeric.cols(); ++j) {
    for (Eigen::Index i = 0; i < J_numeric.rows(); ++i) {
      const double scale = std::max(std::fabs(J_numeric(i, j)), options.abs_floor);
      const double err = std::fabs(J_analytic(i, j) - J_numeric(i, j)) / scale;
      if (err > tol) ++failing;
      if (err > worst) {
        worst = err;
        worst_i = i;
        worst_j = j;
      }
    }
  }
  if (failing == 0) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg.precision(10);
  msg << failing << " of " << J_numeric.size() << " Jacobian entries off by more than " << tol
      << " (relative above " << options.abs_floor << ", absolute below); worst entry (" << worst_i << ", "
      << worst_j << "): analytic " << J_analytic(worst_i, worst_j) << ", numerical " << J_numeric(worst_i, worst_j)
      << ", normalised error " << worst;
  if (J_numeric.size() <= 100) {
    msg << "\nanalytic:\n" << J_analytic << "\nnumerical:\n" << J_numeric;
  }
  return ::testing::AssertionFailure() << msg.str();
}

// Central differences of f on a vector input (fixed-size or dynamic Eigen column vector).
template <class F, class X>
Eigen::MatrixXd numerical_jacobian(const F& f, const X& x0, const JacobianCheckOptions& options = {}) {
  using Plain = typename X::PlainObject;
  const Plain x_base = x0;
  const Eigen::Index m = detail::flatten(f(x_base)).size();
  Eigen::MatrixXd J(m, x_base.size());
  for (Eigen::Index j = 0; j < x_base.size(); ++j) {
    const double h = options.relative_step * std::max(1.0, std::fabs(x_base[j]));
    Plain x_plus = x_base, x_minus = x_base;
    x_plus[j] += h;
    x_minus[j] -= h;
    // The step actually taken (x_j + h is rounded).
    const double step = x_plus[j] - x_minus[j];
    J.col(j) = (detail::flatten(f(x_plus)) - detail::flatten(f(x_minus))) / step;
  }
  return J;
}

// Central differences through a retraction on the input and a difference on the output.
template <class F, class X, class Plus, class Minus = VectorMinus>
Eigen::MatrixXd numerical_jacobian_manifold(const F& f, const X& x0, int tangent_dim, const Plus& plus,
                                            const JacobianCheckOptions& options = {},
                                            const Minus& minus = Minus()) {
  using Y = typename detail::PlainOf<std::decay_t<decltype(f(x0))>>::type;
  const Y y0 = f(x0);
  const double h = options.manifold_step;
  Eigen::MatrixXd J;
  for (int j = 0; j < tangent_dim; ++j) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(tangent_dim);
    d[j] = h;
    const Y y_plus = f(plus(x0, d));
    const Y y_minus = f(plus(x0, Eigen::VectorXd(-d)));
    const Eigen::VectorXd col = (minus(y_plus, y0) - minus(y_minus, y0)) / (2.0 * h);
    if (j == 0) J.resize(col.size(), tangent_dim);
    J.col(j) = col;
  }
  return J;
}

template <class F, class X, class JDerived>
::testing::AssertionResult jacobian_near(const F& f, const X& x0, const Eigen::MatrixBase<JDerived>& J_analytic,
                                         double tol, const JacobianCheckOptions& options = {}) {
  return compare_jacobians(J_analytic, numerical_jacobian(f, x0, options), tol, options);
}

template <class F, class X, class JDerived>
void expect_jacobian_near(const F& f, const X& x0, const Eigen::MatrixBase<JDerived>& J_analytic, double tol,
                          const JacobianCheckOptions& options = {}) {
  EXPECT_TRUE(jacobian_near(f, x0, J_analytic, tol, options));
}

template <class F, class X, class Plus, class JDerived, class Minus = VectorMinus>
::testing::AssertionResult jacobian_near_manifold(const F& f, const X& x0, const Plus& plus,
                                                  const Eigen::MatrixBase<JDerived>& J_analytic, double tol,
                                                  const JacobianCheckOptions& options = {},
                                                  const Minus& minus = Minus()) {
  const int tangent_dim = static_cast<int>(J_analytic.cols());
  return compare_jacobians(J_analytic, numerical_jacobian_manifold(f, x0, tangent_dim, plus, options, minus), tol,
                           options);
}

template <class F, class X, class Plus, class JDerived, class Minus = VectorMinus>
void expect_jacobian_near_manifold(const F& f, const X& x0, const Plus& plus,
                                   const Eigen::MatrixBase<JDerived>& J_analytic, double tol,
                                   const JacobianCheckOptions& options = {}, const Minus& minus = Minus()) {
  EXPECT_TRUE(jacobian_near_manifold(f, x0, plus, J_analytic, tol, options, minus));
}

}  // namespace test
}  // namespace vic
