// The normal equations of the batch-ml problem and their solution.
//
// Nikolic 2016 eqs. 22-25: the whitened visual rows of frame k touch only that frame's state and the
// shared parameters; the whitened inertial rows of interval k touch the states of frames k-1 and k and
// the parameters. Accumulating each group of rows into its information block (A = sum J'^T J',
// b = -sum J'^T e'), the system is block-tridiagonal in the frame states (15 x 15 blocks) with a
// dense border of P parameters:
//
//     [ D_0   C_1                B_0 ] [dx_0]   [b_0]
//     [ C_1^T D_1  C_2           B_1 ] [dx_1]   [b_1]
//     [       ...  ...  ...      ... ] [ .. ] = [...]
//     [ B_0^T B_1^T ...          A_pp] [dp  ]   [b_p]
//
// BatchSolver eliminates the frame states: the Schur complement S = A_pp - B^T A_xx^-1 B is the
// parameters' marginal information, S^-1 their marginal covariance (no full inverse is formed);
// then dp = S^-1 (b_p - B^T A_xx^-1 b_x) and dx = A_xx^-1 (b_x - B dp). Two ways to do it:
//  - kBlockElimination: block-tridiagonal Cholesky along the chain, one frame at a time:
//      D~_k = D_k - C_k^T D~_k-1^-1 C_k,  B~_k = B_k - C_k^T D~_k-1^-1 B~_k-1,  b~_k likewise,
//      S -= B~_k^T D~_k^-1 B~_k,  s -= B~_k^T D~_k^-1 b~_k,
//    then back substitution dx_k = D~_k^-1 (b~_k - B~_k dp - C_k+1 dx_k+1). O(K (15^3 + 15 P^2)).
//  - kCholmod: A_xx factorised by CHOLMOD (natural ordering: the chain's order is already
//    fill-minimising), A_xx^-1 [b_x | B] by its solve, S and s from those.
// Both give the same step to rounding; bench_batch_ml measures their speed.
// A Levenberg-Marquardt damping adds lambda diag(A) to A.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace vic {

using Matrix15d = Eigen::Matrix<double, 15, 15>;
using Vector15d = Eigen::Matrix<double, 15, 1>;
using Matrix15Xd = Eigen::Matrix<double, 15, Eigen::Dynamic>;

struct BatchNormalEquations {
  int num_frames = 0;
  int num_params = 0;
  std::vector<Matrix15d> D;   // A_kk
  std::vector<Matrix15d> C;   // A_{k-1,k} (C[0] unused)
  std::vector<Matrix15Xd> B;  // A_{k,p}
  Eigen::MatrixXd A_pp;
  std::vector<Vector15d> b_x;
  Eigen::VectorXd b_p;

  void resize(int frames, int params);
  void set_zero();
};

struct BatchStep {
  std::vector<Vector15d> dx;
  Eigen::VectorXd dp;
  // Predicted decrease of the cost (sum of squared whitened residuals) for this step:
  // 2 b^T d - d^T A d.
  double predicted_decrease = 0.0;
};

enum class BatchSolverMethod { kBlockElimination, kCholmod };

class BatchSolver {
 public:
  explicit BatchSolver(BatchSolverMethod method = BatchSolverMethod::kBlockElimination);
  ~BatchSolver();
  BatchSolver(const BatchSolver&) = delete;
  BatchSolver& operator=(const BatchSolver&) = delete;

  // Solves (A + lambda diag(A)) d = b. Returns false if the damped state block or the damped Schur
  // complement is not positive definite. With `schur` non-null it receives S (of the damped system).
  bool solve(const BatchNormalEquations& eq, double lambda, BatchStep* step, Eigen::MatrixXd* schur = nullptr);

  // The Schur complement S of the undamped system (the parameters' marginal information). Returns
  // false if the state block is not positive definite.
  bool schur_complement(const BatchNormalEquations& eq, Eigen::MatrixXd* schur);
  // S and the reduced right-hand side s = b_p - B^T A_xx^-1 b_x of the undamped system (the score
  // tests' gradient and information). Returns false if the state block is not positive definite.
  bool reduce(const BatchNormalEquations& eq, Eigen::MatrixXd* schur, Eigen::VectorXd* rhs);
  // ln det A of the undamped system (frame states and parameters): ln det A_xx + ln det S, A_xx's
  // from its Cholesky pivots (block elimination: the sum of ln det D~_k). For Laplace approximations
  // of the marginal likelihood. Returns false if A is not positive definite.
  bool log_determinant(const BatchNormalEquations& eq, double* log_det);

 private:
  struct Cholmod;
  struct Elimination;
  // Eliminates the states of (A + lambda diag(A)): S and s (s and the stored factors only when
  // with_rhs). Returns false if a pivot is not positive definite.
  bool eliminate(const BatchNormalEquations& eq, double lambda, bool with_rhs, Eigen::MatrixXd* S,
                 Eigen::VectorXd* s);
  // dx from dp after eliminate(..., with_rhs = true).
  void back_substitute(const BatchNormalEquations& eq, const Eigen::VectorXd& dp, std::vector<Vector15d>* dx);

  BatchSolverMethod method_;
  std::unique_ptr<Cholmod> cholmod_;
  std::unique_ptr<Elimination> elimination_;
};

}  // namespace vic
