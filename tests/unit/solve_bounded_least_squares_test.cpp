// Exact box-constrained least squares: the KKT conditions on random problems (full rank and rank
// deficient), brute-force enumeration of active sets for small n, fixed variables, warm starts.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "oris/importer/solve/bounded_least_squares.h"

namespace {

using namespace oris;
using namespace oris::importer;

struct Problem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, lo, hi;
};

// m x n with rank `rank` (n when rank >= n); bounds around 0, the unconstrained minimum often outside.
Problem random_problem(std::mt19937& rng, int m, int n, int rank, bool some_fixed = false) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Problem p;
  auto random_matrix = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = normal(rng);
    return M;
  };
  p.A = rank >= n ? random_matrix(m, n) : Eigen::MatrixXd(random_matrix(m, rank) * random_matrix(rank, n));
  p.b = 3.0 * random_matrix(m, 1);
  p.lo.resize(n);
  p.hi.resize(n);
  for (int i = 0; i < n; ++i) {
    p.lo[i] = -uniform(rng);
    p.hi[i] = uniform(rng);
    if (some_fixed && i % 5 == 2) p.hi[i] = p.lo[i];
  }
  return p;
}

double objective(const Problem& p, const Eigen::VectorXd& x, double lambda = 0.0,
                 const Eigen::VectorXd& x_prev = {}) {
  double e = (p.A * x - p.b).squaredNorm();
  if (lambda != 0.0) e += lambda * (x - x_prev).squaredNorm();
  return e;
}

// KKT for min |Ax - b|^2 + lambda |x - x_prev|^2 on the box: the gradient (relative to its scale) is
// zero on free variables and points out of the box on bound ones.
void expect_kkt(const Problem& p, const BoundedSolution& s, double lambda = 0.0, const Eigen::VectorXd& x_prev = {}) {
  ASSERT_TRUE(s.converged);
  const Eigen::Index n = p.A.cols();
  ASSERT_EQ(s.x.size(), n);
  Eigen::VectorXd g = p.A.transpose() * (p.A * s.x - p.b);
  if (lambda != 0.0) g += lambda * (s.x - x_prev);
  const double scale = (p.A.transpose() * p.A).cwiseAbs().maxCoeff() + (p.A.transpose() * p.b).cwiseAbs().maxCoeff() +
                       lambda * (1.0 + (x_prev.size() ? x_prev.cwiseAbs().maxCoeff() : 0.0));
  const double tol = 1e-9 * scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    ASSERT_GE(s.x[i], p.lo[i]);
    ASSERT_LE(s.x[i], p.hi[i]);
    const BoundState st = s.active[static_cast<size_t>(i)];
    if (p.lo[i] == p.hi[i]) {
      EXPECT_EQ(s.x[i], p.lo[i]);
    } else if (st == BoundState::free) {
      EXPECT_LE(std::abs(g[i]), tol) << "free variable " << i;
    } else if (st == BoundState::lower) {
      EXPECT_EQ(s.x[i], p.lo[i]);
      EXPECT_GE(g[i], -tol) << "variable " << i << " at its lower bound";
    } else {
      EXPECT_EQ(s.x[i], p.hi[i]);
      EXPECT_LE(g[i], tol) << "variable " << i << " at its upper bound";
    }
  }
}

// The minimum by enumerating all 3^n assignments (free, lower, upper): for each, the least-squares
// minimum over the free variables (complete orthogonal decomposition); the smallest feasible one.
double brute_force_minimum(const Problem& p, Eigen::VectorXd& best_x) {
  const int n = static_cast<int>(p.A.cols());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  double best = std::numeric_limits<double>::infinity();
  for (int code = 0; code < total; ++code) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free_set;
    int c = code;
    for (int i = 0; i < n; ++i, c /= 3) {
      if (c % 3 == 0) free_set.push_back(i);
      else x[i] = c % 3 == 1 ? p.lo[i] : p.hi[i];
    }
    if (!free_set.empty()) {
      Eigen::MatrixXd A_F(p.A.rows(), static_cast<Eigen::Index>(free_set.size()));
      for (size_t k = 0; k < free_set.size(); ++k) A_F.col(static_cast<Eigen::Index>(k)) = p.A.col(free_set[k]);
      const Eigen::VectorXd rhs = p.b - p.A * x;
      const Eigen::VectorXd x_F = A_F.completeOrthogonalDecomposition().solve(rhs);
      for (size_t k = 0; k < free_set.size(); ++k) x[free_set[k]] = x_F[static_cast<Eigen::Index>(k)];
    }
    bool feasible = true;
    for (int i = 0; i < n; ++i) feasible = feasible && x[i] >= p.lo[i] - 1e-12 && x[i] <= p.hi[i] + 1e-12;
    if (!feasible) continue;
    const double e = objective(p, x);
    if (e < best) best = e, best_x = x;
  }
  return best;
}

TEST(SolveBoundedLeastSquares, KktOnRandomFullRankProblems) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + trial % 56;
    const Problem p = random_problem(rng, n + 20 + trial % 7, n, n, trial % 3 == 0);
    const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(p, s);
  }
}

TEST(SolveBoundedLeastSquares, KktOnRankDeficientProblems) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6 + trial % 55;
    const int rank = std::max(1, n / 2 - trial % 4);
    // Fewer rows than columns too: rank-deficient by shape.
    const int m = trial % 2 ? n + 10 : n / 2 + 1;
    const Problem p = random_problem(rng, m, n, rank, trial % 4 == 1);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(p, solve_bounded_least_squares(p.A, p.b, p.lo, p.hi));
    // Zero columns (a shape no constraint sees) and duplicate columns.
    Problem q = p;
    q.A.col(0).setZero();
    q.A.col(n - 1) = q.A.col(1);
    expect_kkt(q, solve_bounded_least_squares(q.A, q.b, q.lo, q.hi));
  }
}

TEST(SolveBoundedLeastSquares, MatchesBruteForceEnumerationForSmallN) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 8;
    const bool deficient = trial % 3 == 2;
    const Problem p = random_problem(rng, n + 3, n, deficient ? std::max(1, n - 2) : n, trial % 4 == 3);
    const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi);
    Eigen::VectorXd x_brute;
    const double brute = brute_force_minimum(p, x_brute);
    SCOPED_TRACE("trial " + std::to_string(trial) + " n " + std::to_string(n));
    expect_kkt(p, s);
    EXPECT_NEAR(objective(p, s.x), brute, 1e-9 * (1.0 + brute));
    if (!deficient) {
      EXPECT_LT((s.x - x_brute).cwiseAbs().maxCoeff(), 1e-8);  // unique minimizer
    }
  }
}

TEST(SolveBoundedLeastSquares, InteriorMinimumIsTheUnconstrainedLeastSquaresSolution) {
  std::mt19937 rng(4);
  Problem p = random_problem(rng, 50, 12, 12);
  const Eigen::VectorXd x_ls = p.A.householderQr().solve(p.b);
  p.lo = x_ls.array() - 1.0;
  p.hi = x_ls.array() + 1.0;
  const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi);
  EXPECT_LT((s.x - x_ls).cwiseAbs().maxCoeff(), 1e-10);
  for (BoundState st : s.active) EXPECT_EQ(st, BoundState::free);
}

TEST(SolveBoundedLeastSquares, FixedVariablesStayOnTheirValue) {
  std::mt19937 rng(5);
  Problem p = random_problem(rng, 30, 10, 10);
  p.lo[3] = p.hi[3] = 0.25;
  p.lo[7] = p.hi[7] = -0.5;
  BoundedStart start;
  start.active.assign(10, BoundState::free);  // asked free: still fixed
  const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi, 0.0, {}, start);
  EXPECT_EQ(s.x[3], 0.25);
  EXPECT_EQ(s.x[7], -0.5);
  expect_kkt(p, s);
  // All fixed: the box is a point.
  p.lo = p.hi = Eigen::VectorXd::Constant(10, 0.125);
  const BoundedSolution point = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi);
  EXPECT_TRUE(point.converged);
  EXPECT_EQ(point.x, p.lo);
}

TEST(SolveBoundedLeastSquares, SmoothingEqualsTheAugmentedProblem) {
  std::mt19937 rng(6);
  const Problem p = random_problem(rng, 40, 20, 12);  // rank deficient: the smoothing makes it definite
  Eigen::VectorXd x_prev(20);
  for (int i = 0; i < 20; ++i) x_prev[i] = std::clamp(0.1 * (i - 10), p.lo[i], p.hi[i]);
  const double lambda = 0.7;
  const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi, lambda, x_prev);
  expect_kkt(p, s, lambda, x_prev);
  // [A; sqrt(lambda) I] x = [b; sqrt(lambda) x_prev] without smoothing: the same (unique) minimizer.
  Problem augmented = p;
  augmented.A.resize(60, 20);
  augmented.A << p.A, std::sqrt(lambda) * Eigen::MatrixXd::Identity(20, 20);
  augmented.b.resize(60);
  augmented.b << p.b, std::sqrt(lambda) * x_prev;
  const BoundedSolution t = solve_bounded_least_squares(augmented.A, augmented.b, p.lo, p.hi);
  EXPECT_LT((s.x - t.x).cwiseAbs().maxCoeff(), 1e-9);
  // Huge smoothing: the previous frame.
  const BoundedSolution frozen = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi, 1e12, x_prev);
  EXPECT_LT((frozen.x - x_prev).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SolveBoundedLeastSquares, WarmStartFromTheSolutionTakesOneIteration) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 10; ++trial) {
    const Problem p = random_problem(rng, 80, 60, 60);
    const BoundedSolution cold = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi);
    expect_kkt(p, cold);
    const BoundedSolution warm = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi, 0.0, {}, {cold.x, cold.active});
    EXPECT_EQ(warm.iterations, 1);
    EXPECT_LT((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(cold.iterations, 1);  // the random box binds some variables
    // A nearby problem (the next frame) from the previous solution: same answer as cold.
    Problem next = p;
    next.b += 0.05 * Eigen::VectorXd::Ones(80);
    const BoundedSolution next_cold = solve_bounded_least_squares(next.A, next.b, p.lo, p.hi);
    const BoundedSolution next_warm =
        solve_bounded_least_squares(next.A, next.b, p.lo, p.hi, 0.0, {}, {cold.x, cold.active});
    expect_kkt(next, next_warm);
    EXPECT_LT((next_warm.x - next_cold.x).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE(next_warm.iterations, next_cold.iterations);
  }
}

TEST(SolveBoundedLeastSquares, DegenerateProblemsFromRandomStartsConverge) {
  // The truth on its bounds with zero residual (zero multipliers: degenerate), duplicate columns, and
  // random starting points and active sets: every run reaches a KKT point with the truth's zero energy.
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> pick(-1, 1);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 30;
    Problem p = random_problem(rng, n + 5, n, trial % 2 ? n : std::max(1, n - 3), trial % 3 == 0);
    if (n > 2 && trial % 4 == 0) p.A.col(n - 1) = p.A.col(0);
    Eigen::VectorXd truth(n);
    for (int i = 0; i < n; ++i) {
      const int where = pick(rng);
      truth[i] = where < 0 ? p.lo[i] : where > 0 ? p.hi[i] : p.lo[i] + uniform(rng) * (p.hi[i] - p.lo[i]);
    }
    p.b = p.A * truth;
    BoundedStart start;
    start.x = Eigen::VectorXd::Zero(n);
    start.active.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      start.x[i] = p.lo[i] + uniform(rng) * (p.hi[i] - p.lo[i]);
      start.active[static_cast<size_t>(i)] = static_cast<BoundState>(pick(rng));
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    const BoundedSolution s = solve_bounded_least_squares(p.A, p.b, p.lo, p.hi, 0.0, {}, start);
    expect_kkt(p, s);
    EXPECT_LT(objective(p, s.x), 1e-12 * (1.0 + p.b.squaredNorm()));
  }
}

TEST(SolveBoundedLeastSquares, RejectsMismatchedInput) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(solve_bounded_least_squares(A, b, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
  EXPECT_THROW(solve_bounded_least_squares(A, b, Eigen::VectorXd::Ones(3), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  EXPECT_THROW(solve_bounded_least_squares(A, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
}

}  // namespace
