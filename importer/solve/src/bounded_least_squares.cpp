#include "oris/importer/solve/bounded_least_squares.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oris::importer {

namespace {

// The step d (nf) with H_FF d = -g_F. Pivoted LDLT, its pivots below 1e-13 of the largest dropped:
// on a rank-deficient H_FF (a combination of shapes no constraint sees) that is a basic solution of
// the (consistent) system. Checked: when the residual is above 1e-12 `gradient_scale` (the size of the
// gradient's terms, |f| + |H| |x|), the least-norm solution through the eigendecomposition instead
// (eigenvalues below n eps max dropped).
Eigen::VectorXd free_step(const Eigen::MatrixXd& H_FF, const Eigen::VectorXd& g_F, double gradient_scale) {
  const Eigen::Index nf = H_FF.rows();
  if (nf == 0) return {};
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H_FF);
  if (ldlt.info() == Eigen::Success) {
    const Eigen::VectorXd& D = ldlt.vectorD();
    const double dmax = D.cwiseAbs().maxCoeff();
    if (dmax > 0.0 && D.minCoeff() > -1e-13 * dmax) {
      Eigen::VectorXd d = ldlt.transpositionsP() * (-g_F);
      ldlt.matrixL().solveInPlace(d);
      for (Eigen::Index i = 0; i < nf; ++i) d[i] = D[i] > 1e-13 * dmax ? d[i] / D[i] : 0.0;
      ldlt.matrixU().solveInPlace(d);
      d = ldlt.transpositionsP().transpose() * d;
      const double residual = (H_FF * d + g_F).cwiseAbs().maxCoeff();
      if (residual <= 1e-12 * gradient_scale) return d;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H_FF);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double cutoff = static_cast<double>(nf) * std::numeric_limits<double>::epsilon() *
                        std::max(lambda.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  Eigen::VectorXd coefficients = eig.eigenvectors().transpose() * (-g_F);
  for (Eigen::Index i = 0; i < nf; ++i) coefficients[i] = lambda[i] > cutoff ? coefficients[i] / lambda[i] : 0.0;
  return eig.eigenvectors() * coefficients;
}

}  // namespace

BoundedSolution solve_bounded_quadratic(const Eigen::MatrixXd& H_in, const Eigen::VectorXd& f, const Eigen::VectorXd& lo,
                                        const Eigen::VectorXd& hi, const BoundedStart& start) {
  const Eigen::Index n = f.size();
  if (H_in.rows() != n || H_in.cols() != n || lo.size() != n || hi.size() != n)
    throw std::invalid_argument("solve_bounded_quadratic: H must be n x n and f, lo, hi n long");
  if ((start.x.size() != 0 && start.x.size() != n) ||
      (!start.active.empty() && static_cast<Eigen::Index>(start.active.size()) != n))
    throw std::invalid_argument("solve_bounded_quadratic: the start must be empty or n long");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lo[i] <= hi[i]) || !std::isfinite(lo[i]) || !std::isfinite(hi[i]))
      throw std::invalid_argument("solve_bounded_quadratic: expected finite lo <= hi");

  const Eigen::MatrixXd H = H_in.selfadjointView<Eigen::Lower>();
  BoundedSolution out;
  Eigen::VectorXd& x = out.x;
  x = start.x.size() == n ? start.x : Eigen::VectorXd::Zero(n);
  std::vector<BoundState>& state = out.active;
  state.assign(static_cast<size_t>(n), BoundState::free);
  for (Eigen::Index i = 0; i < n; ++i) {
    const size_t si = static_cast<size_t>(i);
    if (!start.active.empty()) state[si] = start.active[si];
    if (lo[i] == hi[i] && state[si] == BoundState::free) state[si] = BoundState::lower;
    if (state[si] == BoundState::lower) x[i] = lo[i];
    else if (state[si] == BoundState::upper) x[i] = hi[i];
    else x[i] = std::clamp(x[i], lo[i], hi[i]);
  }

  // Scale of the gradient, for the multiplier test: |f| + |H| (1 + |x|) over the box.
  const double box = std::max({1.0, lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()});
  const double scale = n ? f.cwiseAbs().maxCoeff() + H.cwiseAbs().maxCoeff() * box : 0.0;
  const double tolerance = 1e-13 * std::max(scale, std::numeric_limits<double>::min());

  const int max_iterations = 10 * static_cast<int>(n) + 50;
  std::vector<Eigen::Index> free_set;
  Eigen::MatrixXd H_FF;
  Eigen::VectorXd g_F;
  auto solve_free = [&]() {
    free_set.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (state[static_cast<size_t>(i)] == BoundState::free) free_set.push_back(i);
    const Eigen::Index nf = static_cast<Eigen::Index>(free_set.size());
    H_FF.resize(nf, nf);
    g_F.resize(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      for (Eigen::Index c = 0; c < nf; ++c) H_FF(a, c) = H(free_set[static_cast<size_t>(a)], free_set[static_cast<size_t>(c)]);
      g_F[a] = H.row(free_set[static_cast<size_t>(a)]).dot(x) - f[free_set[static_cast<size_t>(a)]];
    }
    ++out.iterations;
    return free_step(H_FF, g_F, scale);
  };

  constexpr int kRoundsFreeingAll = 2;
  int release_rounds = 0;
  while (out.iterations < max_iterations) {
    // 1. Towards the minimum over the free variables, as far as the box allows.
    const Eigen::VectorXd d = solve_free();
    double alpha = 1.0;
    for (size_t a = 0; a < free_set.size(); ++a) {
      const Eigen::Index i = free_set[a];
      const double di = d[static_cast<Eigen::Index>(a)];
      double t = std::numeric_limits<double>::infinity();
      if (di < 0.0) t = (lo[i] - x[i]) / di;
      else if (di > 0.0) t = (hi[i] - x[i]) / di;
      alpha = std::min(alpha, std::max(t, 0.0));
    }
    bool blocked = false;
    for (size_t a = 0; a < free_set.size(); ++a) {
      const Eigen::Index i = free_set[a];
      const double di = d[static_cast<Eigen::Index>(a)];
      const double xi = x[i] + alpha * di;
      // Bind the blocking variables (every one reaching its bound at this alpha) exactly on the bound.
      if (alpha < 1.0 && di < 0.0 && (lo[i] - x[i]) / di <= alpha) {
        x[i] = lo[i], state[static_cast<size_t>(i)] = BoundState::lower, blocked = true;
      } else if (alpha < 1.0 && di > 0.0 && (hi[i] - x[i]) / di <= alpha) {
        x[i] = hi[i], state[static_cast<size_t>(i)] = BoundState::upper, blocked = true;
      } else {
        x[i] = std::clamp(xi, lo[i], hi[i]);
      }
    }
    if (blocked) continue;

    // 2. At the free minimum: free the bound variable whose gradient points most into the box. The
    // first kRoundsFreeingAll rounds free every such variable at once (a warm start far from the new
    // active set then needs a few solves, not one per change); later rounds free one, the classic rule
    // whose objective decrease guarantees termination.
    const Eigen::VectorXd g = H * x - f;
    Eigen::Index release = -1;
    double worst = tolerance;
    const bool free_all = release_rounds < kRoundsFreeingAll;
    for (Eigen::Index i = 0; i < n; ++i) {
      const BoundState s = state[static_cast<size_t>(i)];
      if (s == BoundState::free || lo[i] == hi[i]) continue;
      const double into_box = s == BoundState::lower ? -g[i] : g[i];  // > 0: moving off the bound descends
      if (into_box > tolerance && free_all) state[static_cast<size_t>(i)] = BoundState::free, release = i;
      if (into_box > worst) worst = into_box, release = i;
    }
    if (release < 0) {
      out.converged = true;
      break;
    }
    state[static_cast<size_t>(release)] = BoundState::free;
    ++release_rounds;
  }
  return out;
}

BoundedSolution solve_bounded_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double lambda,
                                            const Eigen::VectorXd& x_prev, const BoundedStart& start) {
  if (A.rows() != b.size()) throw std::invalid_argument("solve_bounded_least_squares: A must have b.size() rows");
  const Eigen::Index n = A.cols();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  H.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
  Eigen::VectorXd f = A.transpose() * b;
  if (lambda != 0.0) {
    if (x_prev.size() != n) throw std::invalid_argument("solve_bounded_least_squares: x_prev must be n long");
    H.diagonal().array() += lambda;
    f += lambda * x_prev;
  }
  return solve_bounded_quadratic(H, f, lo, hi, start);
}

}  // namespace oris::importer
