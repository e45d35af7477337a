#include "estimate/batch_system.hpp"

#include <Eigen/Cholesky>
#include <cholmod.h>
#include <cmath>

namespace vic {

void BatchNormalEquations::resize(int frames, int params) {
  num_frames = frames;
  num_params = params;
  D.resize(frames);
  C.resize(frames);
  B.assign(frames, Matrix15Xd(15, params));
  A_pp.resize(params, params);
  b_x.resize(frames);
  b_p.resize(params);
  set_zero();
}

void BatchNormalEquations::set_zero() {
  for (int k = 0; k < num_frames; ++k) {
    D[k].setZero();
    C[k].setZero();
    B[k].setZero();
    b_x[k].setZero();
  }
  A_pp.setZero();
  b_p.setZero();
}

// ------------------------------------------------------------------------------------------------
// Block elimination along the chain.

struct BatchSolver::Elimination {
  std::vector<Eigen::LLT<Matrix15d>> L;  // Cholesky of each pivot D~_k
  std::vector<Matrix15Xd> Bt;            // B~_k
  std::vector<Vector15d> bt;             // b~_k
};

// ------------------------------------------------------------------------------------------------
// CHOLMOD on the state block.

struct BatchSolver::Cholmod {
  cholmod_common common;
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense* rhs = nullptr;
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;  // solve2 workspace
  cholmod_dense* E = nullptr;  // solve2 workspace
  int frames = -1;
  int rhs_cols = -1;

  Cholmod() {
    cholmod_start(&common);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = 0;
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = 1;
    common.print = 0;
  }
  ~Cholmod() {
    release();
    cholmod_finish(&common);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  void release() {
    if (A) cholmod_free_sparse(&A, &common);
    if (L) cholmod_free_factor(&L, &common);
    if (rhs) cholmod_free_dense(&rhs, &common);
    if (X) cholmod_free_dense(&X, &common);
    if (Y) cholmod_free_dense(&Y, &common);
    if (E) cholmod_free_dense(&E, &common);
    frames = -1;
    rhs_cols = -1;
  }

  // The pattern of the upper triangle of A_xx in compressed columns: column 15 k + c holds rows
  // 15 (k - 1) .. 15 (k - 1) + 14 (the block C_k) and 15 k .. 15 k + c (the upper part of D_k).
  void build_pattern(int num_frames) {
    release();
    const int n = 15 * num_frames;
    const size_t nnz =
        static_cast<size_t>(num_frames) * 120 + static_cast<size_t>(num_frames > 0 ? num_frames - 1 : 0) * 225;
    A = cholmod_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &common);
    int* p = static_cast<int*>(A->p);
    int* i = static_cast<int*>(A->i);
    int pos = 0;
    for (int k = 0; k < num_frames; ++k) {
      for (int c = 0; c < 15; ++c) {
        p[15 * k + c] = pos;
        if (k > 0) {
          for (int r = 0; r < 15; ++r) i[pos++] = 15 * (k - 1) + r;
        }
        for (int r = 0; r <= c; ++r) i[pos++] = 15 * k + r;
      }
    }
    p[n] = pos;
    frames = num_frames;
  }

  bool factorize(const BatchNormalEquations& eq, double lambda) {
    if (frames != eq.num_frames) build_pattern(eq.num_frames);
    double* x = static_cast<double*>(A->x);
    int pos = 0;
    for (int k = 0; k < eq.num_frames; ++k) {
      for (int c = 0; c < 15; ++c) {
        if (k > 0) {
          for (int r = 0; r < 15; ++r) x[pos++] = eq.C[k](r, c);
        }
        for (int r = 0; r < c; ++r) x[pos++] = eq.D[k](r, c);
        x[pos++] = eq.D[k](c, c) * (1.0 + lambda);
      }
    }
    if (!L) L = cholmod_analyze(A, &common);
    if (!L || !cholmod_factorize(A, L, &common)) return false;
    return common.status == CHOLMOD_OK && L->minor == L->n;
  }

  // X = A_xx^-1 [b_x | B].
  bool solve_rhs(const BatchNormalEquations& eq) {
    const int n = 15 * eq.num_frames;
    const int cols = 1 + eq.num_params;
    if (rhs_cols != cols) {
      if (rhs) cholmod_free_dense(&rhs, &common);
      rhs = cholmod_allocate_dense(n, cols, n, CHOLMOD_REAL, &common);
      rhs_cols = cols;
    }
    double* r = static_cast<double*>(rhs->x);
    for (int k = 0; k < eq.num_frames; ++k) {
      Eigen::Map<Vector15d>(r + 15 * k) = eq.b_x[k];
      for (int j = 0; j < eq.num_params; ++j) {
        Eigen::Map<Vector15d>(r + static_cast<size_t>(1 + j) * n + 15 * k) = eq.B[k].col(j);
      }
    }
    return cholmod_solve2(CHOLMOD_A, L, rhs, nullptr, &X, nullptr, &Y, &E, &common) != 0;
  }
};

// ------------------------------------------------------------------------------------------------

BatchSolver::BatchSolver(BatchSolverMethod method) : method_(method) {
  if (method_ == BatchSolverMethod::kCholmod) {
    cholmod_ = std::make_unique<Cholmod>();
  } else {
    elimination_ = std::make_unique<Elimination>();
  }
}

BatchSolver::~BatchSolver() = default;

bool BatchSolver::eliminate(const BatchNormalEquations& eq, double lambda, bool with_rhs, Eigen::MatrixXd* S,
                            Eigen::VectorXd* s) {
  const int K = eq.num_frames;
  const int P = eq.num_params;
  *S = eq.A_pp;
  if (with_rhs) *s = eq.b_p;

  if (method_ == BatchSolverMethod::kCholmod) {
    Cholmod& m = *cholmod_;
    if (!m.factorize(eq, lambda) || !m.solve_rhs(eq)) return false;
    const int n = 15 * K;
    const double* x = static_cast<const double*>(m.X->x);
    const Eigen::Map<const Eigen::MatrixXd> Xb(x, n, 1);
    const Eigen::Map<const Eigen::MatrixXd> XB(x + n, n, P);
    for (int k = 0; k < K; ++k) {
      S->noalias() -= eq.B[k].transpose() * XB.middleRows(15 * k, 15);
      if (with_rhs) s->noalias() -= eq.B[k].transpose() * Xb.middleRows(15 * k, 15);
    }
  } else {
    Elimination& m = *elimination_;
    m.L.resize(K);
    if (static_cast<int>(m.Bt.size()) != K || (K > 0 && m.Bt[0].cols() != P)) m.Bt.assign(K, Matrix15Xd(15, P));
    m.bt.resize(K);
    Matrix15Xd V(15, P);  // L_k^-1 B~_k
    Vector15d u;          // L_k^-1 b~_k
    Matrix15d L_inv;      // L_k^-1 (explicit: fixed-size products beat dynamic triangular solves)
    for (int k = 0; k < K; ++k) {
      Matrix15d M = eq.D[k];
      M.diagonal() *= 1.0 + lambda;
      m.Bt[k] = eq.B[k];
      m.bt[k] = eq.b_x[k];
      if (k > 0) {
        // Eliminate frame k-1: U = L_k-1^-1 C_k.
        const Matrix15d U = L_inv.lazyProduct(eq.C[k]);
        M.noalias() -= U.transpose().lazyProduct(U);
        m.Bt[k].noalias() -= U.transpose().lazyProduct(V);
        if (with_rhs) m.bt[k].noalias() -= U.transpose() * u;
      }
      m.L[k].compute(M);
      if (m.L[k].info() != Eigen::Success) return false;
      L_inv.setIdentity();
      m.L[k].matrixL().solveInPlace(L_inv);
      V.noalias() = L_inv.lazyProduct(m.Bt[k]);
      S->noalias() -= V.transpose().lazyProduct(V);
      if (with_rhs) {
        u.noalias() = L_inv * m.bt[k];
        s->noalias() -= V.transpose() * u;
      }
    }
  }
  *S = 0.5 * (*S + S->transpose());
  return S->allFinite();
}

void BatchSolver::back_substitute(const BatchNormalEquations& eq, const Eigen::VectorXd& dp,
                                  std::vector<Vector15d>* dx) {
  const int K = eq.num_frames;
  const int P = eq.num_params;
  dx->resize(K);
  if (method_ == BatchSolverMethod::kCholmod) {
    // dx = A_xx^-1 (b_x - B dp) = X_b - X_B dp.
    const int n = 15 * K;
    const double* x = static_cast<const double*>(cholmod_->X->x);
    const Eigen::Map<const Eigen::MatrixXd> Xb(x, n, 1);
    const Eigen::Map<const Eigen::MatrixXd> XB(x + n, n, P);
    for (int k = 0; k < K; ++k) {
      (*dx)[k] = Xb.middleRows<15>(15 * k);
      if (P > 0) (*dx)[k].noalias() -= XB.middleRows(15 * k, 15) * dp;
    }
    return;
  }
  Elimination& m = *elimination_;
  for (int k = K - 1; k >= 0; --k) {
    Vector15d r = m.bt[k];
    if (P > 0) r.noalias() -= m.Bt[k] * dp;
    if (k + 1 < K) r.noalias() -= eq.C[k + 1] * (*dx)[k + 1];
    (*dx)[k] = m.L[k].solve(r);
  }
}

bool BatchSolver::solve(const BatchNormalEquations& eq, double lambda, BatchStep* step, Eigen::MatrixXd* schur_out) {
  Eigen::MatrixXd S;
  Eigen::VectorXd s;
  if (!eliminate(eq, lambda, true, &S, &s)) return false;
  const int P = eq.num_params;
  for (int j = 0; j < P; ++j) S(j, j) += lambda * eq.A_pp(j, j);
  step->dp.resize(P);
  if (P > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return false;
    step->dp = llt.solve(s);
  }
  back_substitute(eq, step->dp, &step->dx);
  // Predicted decrease = 2 b^T d - d^T A d = b^T d + lambda d^T diag(A) d.
  double decrease = 0.0;
  for (int k = 0; k < eq.num_frames; ++k) {
    decrease += eq.b_x[k].dot(step->dx[k]) +
                lambda * (eq.D[k].diagonal().array() * step->dx[k].array().square()).sum();
  }
  if (P > 0) {
    decrease += eq.b_p.dot(step->dp) + lambda * (eq.A_pp.diagonal().array() * step->dp.array().square()).sum();
  }
  step->predicted_decrease = decrease;
  if (schur_out) *schur_out = S;
  if (!step->dp.allFinite()) return false;
  for (const Vector15d& d : step->dx) {
    if (!d.allFinite()) return false;
  }
  return true;
}

bool BatchSolver::schur_complement(const BatchNormalEquations& eq, Eigen::MatrixXd* schur) {
  Eigen::VectorXd unused;
  return eliminate(eq, 0.0, false, schur, &unused);
}

bool BatchSolver::reduce(const BatchNormalEquations& eq, Eigen::MatrixXd* schur, Eigen::VectorXd* rhs) {
  return eliminate(eq, 0.0, true, schur, rhs);
}

bool BatchSolver::log_determinant(const BatchNormalEquations& eq, double* log_det) {
  Eigen::MatrixXd S;
  Eigen::VectorXd unused;
  if (!eliminate(eq, 0.0, false, &S, &unused)) return false;
  double sum = 0.0;  // ln det A_xx = 2 sum ln diag(L)
  if (method_ == BatchSolverMethod::kCholmod) {
    const cholmod_factor* L = cholmod_->L;  // simplicial LL^T: each column's diagonal entry first
    const int* p = static_cast<const int*>(L->p);
    const double* x = static_cast<const double*>(L->x);
    for (size_t j = 0; j < L->n; ++j) sum += 2.0 * std::log(x[p[j]]);
  } else {
    for (const Eigen::LLT<Matrix15d>& L : elimination_->L) sum += 2.0 * L.matrixLLT().diagonal().array().log().sum();
  }
  if (eq.num_params > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return false;
    sum += 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  }
  *log_det = sum;
  return std::isfinite(sum);
}

}  // namespace vic
