// The batch normal equations' solvers (lib/estimate/batch_system) against a dense solve of the
// same system.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "estimate/batch_system.hpp"

namespace vic {
namespace {

// A random block-tridiagonal-with-border system built from random rows, as the batch problem
// builds it: per-frame rows on (state k, first 6 parameters), per-interval rows on (k-1, k, rest).
struct DenseSystem {
  BatchNormalEquations eq;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

DenseSystem random_system(int K, int P, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  DenseSystem d;
  const int N = 15 * K + P;
  d.A = Eigen::MatrixXd::Zero(N, N);
  d.b = Eigen::VectorXd::Zero(N);
  auto add_rows = [&](const std::vector<int>& cols, int rows) {
    Eigen::MatrixXd J(rows, cols.size());
    Eigen::VectorXd e(rows);
    for (int i = 0; i < rows; ++i) {
      e(i) = n(rng);
      for (size_t j = 0; j < cols.size(); ++j) J(i, j) = n(rng);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jte = J.transpose() * e;
    for (size_t a = 0; a < cols.size(); ++a) {
      d.b(cols[a]) -= Jte(a);
      for (size_t c = 0; c < cols.size(); ++c) d.A(cols[a], cols[c]) += JtJ(a, c);
    }
  };
  for (int k = 0; k < K; ++k) {
    std::vector<int> cols;
    for (int i = 0; i < 6; ++i) cols.push_back(15 * k + i);
    for (int i = 0; i < std::min(P, 6); ++i) cols.push_back(15 * K + i);
    add_rows(cols, 20);
  }
  for (int k = 1; k < K; ++k) {
    std::vector<int> cols;
    for (int i = 0; i < 30; ++i) cols.push_back(15 * (k - 1) + i);
    for (int i = std::min(P, 6); i < P; ++i) cols.push_back(15 * K + i);
    add_rows(cols, 15);
  }
  d.eq.resize(K, P);
  for (int k = 0; k < K; ++k) {
    d.eq.D[k] = d.A.block<15, 15>(15 * k, 15 * k);
    if (k > 0) d.eq.C[k] = d.A.block<15, 15>(15 * (k - 1), 15 * k);
    d.eq.B[k] = d.A.block(15 * k, 15 * K, 15, P);
    d.eq.b_x[k] = d.b.segment<15>(15 * k);
  }
  d.eq.A_pp = d.A.bottomRightCorner(P, P);
  d.eq.b_p = d.b.tail(P);
  return d;
}

class BatchSystemSolvers : public ::testing::TestWithParam<BatchSolverMethod> {};

TEST_P(BatchSystemSolvers, MatchDenseSolve) {
  const int K = 12, P = 11;
  const DenseSystem d = random_system(K, P, 3);
  for (double lambda : {0.0, 1e-3}) {
    Eigen::MatrixXd A = d.A;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::VectorXd x = A.ldlt().solve(d.b);
    BatchSolver solver(GetParam());
    BatchStep step;
    Eigen::MatrixXd S;
    ASSERT_TRUE(solver.solve(d.eq, lambda, &step, &S));
    double err = 0.0;
    for (int k = 0; k < K; ++k) err = std::max(err, (step.dx[k] - x.segment<15>(15 * k)).cwiseAbs().maxCoeff());
    err = std::max(err, (step.dp - x.tail(P)).cwiseAbs().maxCoeff());
    EXPECT_LT(err, 1e-9 * x.cwiseAbs().maxCoeff()) << "lambda " << lambda;
    const double predicted = 2.0 * d.b.dot(x) - x.dot(d.A * x);
    EXPECT_NEAR(step.predicted_decrease, predicted, 1e-9 * std::abs(predicted));
  }
  // The Schur complement is the inverse of the parameters' block of the inverse.
  BatchSolver solver(GetParam());
  Eigen::MatrixXd S;
  ASSERT_TRUE(solver.schur_complement(d.eq, &S));
  const Eigen::MatrixXd cov = d.A.inverse().bottomRightCorner(P, P);
  EXPECT_LT((S.inverse() - cov).cwiseAbs().maxCoeff(), 1e-9 * cov.cwiseAbs().maxCoeff());
}

TEST_P(BatchSystemSolvers, RejectsSingularStateBlock) {
  DenseSystem d = random_system(5, 3, 4);
  d.eq.D[2].setZero();
  d.eq.C[2].setZero();
  d.eq.C[3].setZero();
  d.eq.B[2].setZero();
  BatchSolver solver(GetParam());
  BatchStep step;
  EXPECT_FALSE(solver.solve(d.eq, 0.0, &step));
}

INSTANTIATE_TEST_SUITE_P(BatchSystem, BatchSystemSolvers,
                         ::testing::Values(BatchSolverMethod::kBlockElimination, BatchSolverMethod::kCholmod));

}  // namespace
}  // namespace vic
