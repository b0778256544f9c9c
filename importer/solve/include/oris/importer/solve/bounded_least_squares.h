// Exact box-constrained least squares, step 1 of the solve (paper eq. 3):
//   min_w |A w - b|^2 + lambda |w - w_prev|^2   subject to  lo <= w <= hi
// on the normal equations H = A^T A + lambda I (n x n, n = #shapes), by a primal active-set method (BVLS
// on the normal equations) that stops at the KKT conditions; rank-deficient H and lo == hi are handled,
// and a warm start with an unchanged active set needs one solve. Pure functions (safe to call
// concurrently). Errors: std::invalid_argument on mismatched sizes or lo > hi. The method:
// docs/solve.md, "Step 1: the bounded fit".
#pragma once

#include <Eigen/Core>
#include <vector>

namespace oris::importer {

// Where a variable is: inside the box, or held at a bound.
enum class BoundState : signed char { lower = -1, free = 0, upper = 1 };

struct BoundedStart {
  Eigen::VectorXd x;               // n, clamped into the box; empty: 0 clamped
  std::vector<BoundState> active;  // n; empty: every variable free (except lo == hi)
};

struct BoundedSolution {
  Eigen::VectorXd x;               // n, the minimizer, lo <= x <= hi exactly
  std::vector<BoundState> active;  // n: which bound each variable sits on (free inside)
  int iterations = 0;              // free-set solves
  bool converged = false;          // false only when the iteration cap (10 n + 50) was reached
};

// min 1/2 x^T H x - f^T x, lo <= x <= hi. H: n x n symmetric positive semi-definite (only its lower
// triangle is read); lo <= hi elementwise (finite). Throws std::invalid_argument on mismatched sizes
// or lo > hi.
BoundedSolution solve_bounded_quadratic(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& lo,
                                        const Eigen::VectorXd& hi, const BoundedStart& start = {});

// min |A x - b|^2 + lambda |x - x_prev|^2, lo <= x <= hi (x_prev may be empty when lambda == 0).
BoundedSolution solve_bounded_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double lambda = 0.0,
                                            const Eigen::VectorXd& x_prev = {}, const BoundedStart& start = {});

}  // namespace oris::importer
