#include "oris/importer/solve/corrective_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseQR>
#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "oris/importer/core/input_error.h"
#include "oris/importer/solve/cotangent_laplacian.h"

namespace oris::importer {

namespace {

constexpr const char* kWho = "CorrectiveSolver";

std::vector<int> checked_set(const std::vector<int>& vertices, int vertex_count, const char* field) {
  std::vector<int> out = vertices;
  for (size_t i = 0; i < out.size(); ++i)
    if (out[i] < 0 || out[i] >= vertex_count)
      throw InputError(kWho, std::string(field) + "[" + std::to_string(i) + "]",
                       "expected a vertex index in [0, " + std::to_string(vertex_count) + "), got " + std::to_string(out[i]));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

using Triplets = std::vector<Eigen::Triplet<double>>;

// kron(A, I3): block (i, j) = A_ij I3, rows and columns interleaved (3 v + c).
void add_kron_i3(const Eigen::SparseMatrix<double>& a, Eigen::Index row_offset, Triplets& out) {
  for (int col = 0; col < a.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, col); it; ++it)
      for (int c = 0; c < 3; ++c) out.emplace_back(3 * (row_offset + it.row()) + c, 3 * col + c, it.value());
}

}  // namespace

CorrectiveSolver::~CorrectiveSolver() = default;

CorrectiveSolver::CorrectiveSolver(const Vertices& neutral, const Triangles& triangles,
                                   const std::vector<int>& corrective_vertices, const std::vector<int>& fixed_vertices,
                                   double laplacian_weight, const std::vector<int>& constrained_hint)
    : vertex_count_(static_cast<int>(neutral.rows())), laplacian_weight_(laplacian_weight) {
  if (!(laplacian_weight > 0.0) || !std::isfinite(laplacian_weight))
    throw InputError(kWho, "laplacian_weight", "expected a finite weight > 0, got " + message_number(laplacian_weight));
  std::vector<int> corrective = checked_set(corrective_vertices, vertex_count_, "corrective_vertices");
  if (corrective_vertices.empty()) {
    corrective.resize(static_cast<size_t>(vertex_count_));
    for (int v = 0; v < vertex_count_; ++v) corrective[static_cast<size_t>(v)] = v;
  }
  const std::vector<int> fixed = checked_set(fixed_vertices, vertex_count_, "fixed_vertices");
  const Eigen::SparseMatrix<double> laplacian = cotangent_laplacian(neutral, triangles, corrective);  // #C x #C

  // Free = corrective and not fixed.
  std::vector<char> is_fixed(static_cast<size_t>(vertex_count_), 0);
  for (int v : fixed) is_fixed[static_cast<size_t>(v)] = 1;
  free_index_.assign(static_cast<size_t>(vertex_count_), -1);
  std::vector<int> column_of_local;  // corrective row -> free index, -1 when fixed
  for (int v : corrective) {
    if (is_fixed[static_cast<size_t>(v)]) {
      column_of_local.push_back(-1);
      continue;
    }
    free_index_[static_cast<size_t>(v)] = static_cast<int>(free_vertices_.size());
    column_of_local.push_back(static_cast<int>(free_vertices_.size()));
    free_vertices_.push_back(v);
  }
  const int free_n = free_count();

  // K = L's free columns, and the free vertices no fixed vertex reaches through the mesh (damped).
  Triplets k_entries;
  std::vector<std::vector<int>> neighbours(corrective.size());
  for (int col = 0; col < laplacian.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, col); it; ++it) {
      if (column_of_local[static_cast<size_t>(col)] >= 0)
        k_entries.emplace_back(it.row(), column_of_local[static_cast<size_t>(col)], it.value());
      if (it.row() != col) neighbours[static_cast<size_t>(col)].push_back(static_cast<int>(it.row()));
    }
  laplacian_free_.resize(laplacian.rows(), free_n);
  laplacian_free_.setFromTriplets(k_entries.begin(), k_entries.end());
  std::vector<char> reached(corrective.size(), 0);
  std::queue<int> frontier;
  for (size_t i = 0; i < corrective.size(); ++i)
    if (column_of_local[i] < 0) reached[i] = 1, frontier.push(static_cast<int>(i));
  while (!frontier.empty()) {
    const int i = frontier.front();
    frontier.pop();
    for (int j : neighbours[static_cast<size_t>(i)])
      if (!reached[static_cast<size_t>(j)]) reached[static_cast<size_t>(j)] = 1, frontier.push(j);
  }
  for (size_t i = 0; i < corrective.size(); ++i)
    if (!reached[i]) damped_.push_back(column_of_local[i]);

  normal_ = laplacian_weight_ * Eigen::SparseMatrix<double>(laplacian_free_.transpose() * laplacian_free_);
  if (!damped_.empty()) {
    const double mean_diagonal = free_n > 0 ? normal_.diagonal().sum() / free_n : 0.0;
    damping_ = mean_diagonal > 0.0 ? 1e-9 * mean_diagonal : 1.0;
  }
  normal_ = stacked_regularizer().transpose() * stacked_regularizer();
  normal_.makeCompressed();
  if (free_n > 0) factor_.compute(normal_);
  if (free_n > 0 && factor_.info() != Eigen::Success)
    throw InputError(kWho, "corrective_vertices", "expected a corrective mesh whose Laplacian can be factored");
  slot_of_.assign(static_cast<size_t>(free_n), -1);
  checked_set(constrained_hint, vertex_count_, "constrained_hint");  // names the constructor's argument on error
  prepare(constrained_hint);
}

Eigen::SparseMatrix<double> CorrectiveSolver::stacked_regularizer() const {
  Eigen::SparseMatrix<double> stacked(laplacian_free_.rows() + static_cast<Eigen::Index>(damped_.size()), free_count());
  Triplets entries;
  const double s = std::sqrt(laplacian_weight_);
  for (int col = 0; col < laplacian_free_.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian_free_, col); it; ++it)
      entries.emplace_back(it.row(), col, s * it.value());
  for (size_t i = 0; i < damped_.size(); ++i)
    entries.emplace_back(laplacian_free_.rows() + static_cast<Eigen::Index>(i), damped_[i], std::sqrt(damping_));
  stacked.setFromTriplets(entries.begin(), entries.end());
  return stacked;
}

void CorrectiveSolver::prepare(const std::vector<int>& mesh_vertices) {
  std::vector<int> fresh;  // free indices not cached yet
  for (int v : checked_set(mesh_vertices, vertex_count_, "mesh_vertices")) {
    const int f = free_index_[static_cast<size_t>(v)];
    if (f >= 0 && slot_of_[static_cast<size_t>(f)] < 0) fresh.push_back(f);
  }
  if (fresh.empty()) return;
  const Eigen::Index old_size = static_cast<Eigen::Index>(slot_vertex_.size());
  for (int f : fresh) {
    slot_of_[static_cast<size_t>(f)] = static_cast<int>(slot_vertex_.size());
    slot_vertex_.push_back(f);
  }
  const Eigen::Index size = static_cast<Eigen::Index>(slot_vertex_.size());
  Eigen::MatrixXd grown(size, size);
  grown.topLeftCorner(old_size, old_size) = gram_;
  gram_.swap(grown);
  // Columns of N^-1 for the new vertices, in batches (a dense #free x batch block at a time).
  constexpr Eigen::Index kBatch = 128;
  for (Eigen::Index start = old_size; start < size; start += kBatch) {
    const Eigen::Index n = std::min(kBatch, size - start);
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(free_count(), n);
    for (Eigen::Index j = 0; j < n; ++j) unit(slot_vertex_[static_cast<size_t>(start + j)], j) = 1.0;
    const Eigen::MatrixXd columns = factor_.solve(unit);  // #free x n
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < size; ++i) {
        const double g = columns(slot_vertex_[static_cast<size_t>(i)], j);
        gram_(i, start + j) = g;
        gram_(start + j, i) = g;
      }
  }
}

std::vector<CorrectiveSolver::Row> CorrectiveSolver::rows_of(const Vertices& blend,
                                                             const std::vector<PointConstraint>& constraints) const {
  if (blend.rows() != vertex_count_)
    throw InputError(kWho, "blend", "expected " + std::to_string(vertex_count_) + " vertices, got " + std::to_string(blend.rows()));
  std::vector<Row> rows;
  rows.reserve(constraints.size() * 3);
  for (size_t i = 0; i < constraints.size(); ++i) {
    const PointConstraint& c = constraints[i];
    const std::string path = "constraints[" + std::to_string(i) + "]";
    if (!(c.omega >= 0.0) || !std::isfinite(c.omega))
      throw InputError(kWho, path + ".omega", "expected a finite weight >= 0, got " + message_number(c.omega));
    if (c.target == PointTarget::pixel && !std::isfinite(c.inverse_depth))
      throw InputError(kWho, path + ".inverse_depth", "expected a finite row scale, got " + message_number(c.inverse_depth));
    Row row;
    Eigen::Vector3d x0 = Eigen::Vector3d::Zero();  // the skin point on V_blend
    for (int k = 0; k < 3; ++k) {
      const double w = c.weights[static_cast<size_t>(k)];
      if (w == 0.0) continue;  // unused slot
      const int v = c.vertices[static_cast<size_t>(k)];
      if (v < 0 || v >= vertex_count_)
        throw InputError(kWho, path + ".vertices[" + std::to_string(k) + "]",
                         "expected a vertex index in [0, " + std::to_string(vertex_count_) + ")");
      x0 += w * blend.row(v).transpose();
      const int f = free_index_[static_cast<size_t>(v)];
      if (f < 0) continue;
      int j = 0;
      while (j < row.count && row.free[static_cast<size_t>(j)] != f) ++j;
      if (j == row.count) row.free[static_cast<size_t>(row.count++)] = f;
      row.beta[static_cast<size_t>(j)] += w;
    }
    if (row.count == 0 || c.omega == 0.0) continue;  // nothing free: a constant of the energy
    // constraint_rows: residual = a x + c, weight and pixel row scale folded in (sqrt(omega) * inverse_depth).
    const ConstraintRows cr = constraint_rows(c);
    const Eigen::Vector3d residual0 = cr.a * x0 + cr.c;  // at dV = 0
    for (int r = 0; r < cr.rows; ++r) {
      row.q = cr.a.row(r).transpose();
      row.b = -residual0[r];
      rows.push_back(row);
    }
  }
  return rows;
}

Vertices CorrectiveSolver::scatter(const Eigen::MatrixXd& free_dv) const {
  Vertices dv = Vertices::Zero(vertex_count_, 3);
  for (int f = 0; f < free_count(); ++f) dv.row(free_vertices_[static_cast<size_t>(f)]) = free_dv.row(f);
  return dv;
}

Vertices CorrectiveSolver::solve(const Vertices& blend, const std::vector<PointConstraint>& constraints) const {
  const std::vector<Row> rows = rows_of(blend, constraints);
  if (rows.empty()) return Vertices::Zero(vertex_count_, 3);
  // Merge the rows on one surface point (same free vertices and weights): their energy is
  // x^T A x - 2 g^T x + const, A = sum q q^T (3 x 3), g = sum b q; re-expressed as <= 3 unit-weight
  // rows sqrt(lambda) u . x = (u . g) / sqrt(lambda) over A's eigenpairs with lambda > 0.
  struct Point {
    std::array<int, 3> slot{};
    std::array<double, 3> beta{};
    int count = 0;
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
  };
  std::map<std::vector<std::pair<int, double>>, size_t> point_of;
  std::vector<Point> points;
  for (const Row& row : rows) {
    std::vector<std::pair<int, double>> key;
    for (int k = 0; k < row.count; ++k) key.emplace_back(row.free[static_cast<size_t>(k)], row.beta[static_cast<size_t>(k)]);
    std::sort(key.begin(), key.end());
    auto [it, inserted] = point_of.try_emplace(key, points.size());
    if (inserted) {
      Point p;
      p.count = row.count;
      for (int k = 0; k < row.count; ++k) {
        const int f = key[static_cast<size_t>(k)].first;
        const int slot = slot_of_[static_cast<size_t>(f)];
        if (slot < 0)
          throw std::logic_error("CorrectiveSolver::solve: free vertex " + std::to_string(free_vertices_[static_cast<size_t>(f)]) +
                                 " is not cached; prepare() it (or pass it in constrained_hint) before solving");
        p.slot[static_cast<size_t>(k)] = slot;
        p.beta[static_cast<size_t>(k)] = key[static_cast<size_t>(k)].second;
      }
      points.push_back(p);
    }
    Point& p = points[it->second];
    p.a += row.q * row.q.transpose();
    p.g += row.b * row.q;
  }

  std::vector<int> row_point;        // reduced row -> point
  std::vector<Eigen::Vector3d> row_r;  // reduced row direction r_i
  std::vector<double> row_t;           // reduced row target t_i
  for (size_t pi = 0; pi < points.size(); ++pi) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(points[pi].a);
    const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
    for (int j = 0; j < 3; ++j) {
      const double lambda = eigen.eigenvalues()[j];
      if (!(lambda > 1e-13 * largest)) continue;
      const Eigen::Vector3d u = eigen.eigenvectors().col(j);
      row_point.push_back(static_cast<int>(pi));
      row_r.push_back(std::sqrt(lambda) * u);
      row_t.push_back(u.dot(points[pi].g) / std::sqrt(lambda));
    }
  }
  const auto k = static_cast<Eigen::Index>(row_t.size());
  if (k == 0) return Vertices::Zero(vertex_count_, 3);

  // b_p^T G b_q for every pair of points, then H = I + (U M0^-1 U^T).
  const auto n_points = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd point_gram(n_points, n_points);
  for (Eigen::Index p = 0; p < n_points; ++p)
    for (Eigen::Index q = p; q < n_points; ++q) {
      const Point& a = points[static_cast<size_t>(p)];
      const Point& b = points[static_cast<size_t>(q)];
      double sum = 0.0;
      for (int i = 0; i < a.count; ++i)
        for (int j = 0; j < b.count; ++j)
          sum += a.beta[static_cast<size_t>(i)] * b.beta[static_cast<size_t>(j)] *
                 gram_(a.slot[static_cast<size_t>(i)], b.slot[static_cast<size_t>(j)]);
      point_gram(p, q) = sum;
      point_gram(q, p) = sum;
    }
  Eigen::MatrixXd h(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      const double value = point_gram(row_point[static_cast<size_t>(i)], row_point[static_cast<size_t>(j)]) *
                           row_r[static_cast<size_t>(i)].dot(row_r[static_cast<size_t>(j)]);
      h(i, j) = value;
      h(j, i) = value;
    }
  h.diagonal().array() += 1.0;
  const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(row_t.data(), k);
  const Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() != Eigen::Success) return solve_direct(blend, constraints);  // I + H is SPD; only round-off gets here
  const Eigen::VectorXd lambda = llt.solve(t);

  // x = M0^-1 U^T lambda: scatter U^T lambda onto the free vertices, then back-substitute with N.
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(free_count(), 3);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Point& p = points[static_cast<size_t>(row_point[static_cast<size_t>(i)])];
    for (int a = 0; a < p.count; ++a)
      rhs.row(slot_vertex_[static_cast<size_t>(p.slot[static_cast<size_t>(a)])]) +=
          (p.beta[static_cast<size_t>(a)] * lambda[i]) * row_r[static_cast<size_t>(i)].transpose();
  }
  return scatter(factor_.solve(rhs));
}

Vertices CorrectiveSolver::solve_direct(const Vertices& blend, const std::vector<PointConstraint>& constraints) const {
  const std::vector<Row> rows = rows_of(blend, constraints);
  if (rows.empty()) return Vertices::Zero(vertex_count_, 3);
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(free_count());
  Triplets entries;
  add_kron_i3(normal_, 0, entries);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (const Row& row : rows)
    for (int a = 0; a < row.count; ++a)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index ia = 3 * row.free[static_cast<size_t>(a)] + c;
        const double ua = row.beta[static_cast<size_t>(a)] * row.q[c];
        rhs[ia] += ua * row.b;
        for (int b = 0; b < row.count; ++b)
          for (int d = 0; d < 3; ++d)
            entries.emplace_back(ia, 3 * row.free[static_cast<size_t>(b)] + d,
                                 ua * row.beta[static_cast<size_t>(b)] * row.q[d]);
      }
  Eigen::SparseMatrix<double> normal(n, n);
  normal.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
  if (ldlt.info() != Eigen::Success) throw InputError(kWho, "solve_direct", "expected a factorable normal matrix");
  const Eigen::VectorXd x = ldlt.solve(rhs);
  return scatter(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(x.data(), free_count(), 3));
}

Vertices CorrectiveSolver::solve_qr(const Vertices& blend, const std::vector<PointConstraint>& constraints) const {
  const std::vector<Row> rows = rows_of(blend, constraints);
  if (rows.empty()) return Vertices::Zero(vertex_count_, 3);
  const Eigen::SparseMatrix<double> regularizer = stacked_regularizer();
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(free_count());
  const Eigen::Index first_row = 3 * regularizer.rows();
  Triplets entries;
  add_kron_i3(regularizer, 0, entries);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(first_row + static_cast<Eigen::Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const Eigen::Index r = first_row + static_cast<Eigen::Index>(i);
    rhs[r] = row.b;
    for (int a = 0; a < row.count; ++a)
      for (int c = 0; c < 3; ++c)
        entries.emplace_back(r, 3 * row.free[static_cast<size_t>(a)] + c, row.beta[static_cast<size_t>(a)] * row.q[c]);
  }
  Eigen::SparseMatrix<double> stacked(rhs.size(), n);
  stacked.setFromTriplets(entries.begin(), entries.end());
  stacked.makeCompressed();
  Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr(stacked);
  if (qr.info() != Eigen::Success) throw InputError(kWho, "solve_qr", "expected a factorable least-squares system");
  const Eigen::VectorXd x = qr.solve(rhs);
  return scatter(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(x.data(), free_count(), 3));
}

}  // namespace oris::importer
