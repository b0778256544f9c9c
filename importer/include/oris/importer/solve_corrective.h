// Step 2 of the solve (paper section 4.3, eq. 4): the out-of-subspace corrective dV on top of the
// blendshape fit V_blend,
//
//   min_dV  w_L ||L dV||^2 + sum_c omega_c ||r_c(V_blend + dV)||^2,   dV = 0 on fixed and non-corrective vertices
//
// with L the cotangent Laplacian (solve_cotangent_laplacian.h) of the neutral mesh on the triangles among
// the corrective vertices, and r_c a PointConstraint (solve_point_constraints.h) on its skin point
// x = sum_k weights[k] V[vertices[k]] (a slot with weight 0 is unused), rows from constraint_rows(): a pixel
// constraint is eq. 1, algebraic ([m_x P_2 - P_0; m_y P_2 - P_1] [x; 1], linear in x) with energy
// omega * inverse_depth^2 * |residual|^2; a 3D one is eq. 2 with energy omega * |x - p|^2. Markers and curve
// points use eq. 1, bundles and lid points eq. 2.
//
// Exact and fast. The normal matrix is kron(N, I3) + U^T W U with N = w_L K^T K (K = L's columns of the
// free vertices) constant per shot and U the few hundred constraint rows of the frame. N is factored once
// (SimplicialLDLT, AMD ordering); G = N^-1 restricted to the vertices constraints touch is cached by
// prepare() (called at construction for `constrained_hint`). Per frame, the Woodbury / push-through identity
//   x = M0^-1 U^T (W^-1 + U M0^-1 U^T)^-1 b,   M0 = kron(N, I3),   (U M0^-1 U^T)_ij = (b_i^T G b_j)(q_i . q_j)
// costs one dense k x k Cholesky (k <= 3 x distinct surface points: rows on the same surface point are
// merged first) and one 3-column back-substitution with N. solve_direct() (sparse LDLT of the whole
// normal matrix) and solve_qr() (SparseQR of the stacked least-squares system, the paper's method) reach
// the same minimizer and are kept as references. The cache holds a dense #cached x #cached block (8 bytes
// each: 1,682 ICT-FaceKit marker and candidate vertices take 23 MB).
//
// Threads: after construction and prepare(), solve(), solve_direct() and solve_qr() are const and touch
// only locals and read-only members (SimplicialLDLT::solve on the const factor, local right-hand sides), so
// several threads may solve different frames at once. prepare() mutates the cache: call it before the
// threads start, never concurrently with a solve.
//
// A connected piece of the corrective mesh holding no fixed vertex would leave dV free to translate; such
// vertices get a tiny damping eps ||dV||^2 (eps = 1e-9 x the mean diagonal of N) so the minimizer is unique.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <array>
#include <memory>
#include <vector>

#include "oris/importer/blendshape_rig.h"
#include "oris/importer/capture.h"
#include "oris/importer/solve_point_constraints.h"

namespace oris {

// The default weights of eq. 4 (paper section 4.3).
struct CorrectiveWeights {
  double laplacian = 1.0;
  double markers = 1.0;  // 2D markers, eq. 1
  double bundles = 1.0;  // 3D bundles, eq. 2
  double curves = 0.5;   // 2D lip curve points, eq. 1
  double lids = 0.5;     // 3D eyelid points on the cornea, eq. 2
};

// Per-shot solver: precomputes the Laplacian, its factorization and the constrained block of its inverse.
class CorrectiveSolver {
 public:
  // neutral: #V x 3 rig units (the Laplacian's cotangents come from it); corrective_vertices: the
  // vertices dV may move (empty: all); fixed_vertices: held at dV = 0; constrained_hint: vertices the
  // constraints will touch (markers' triangles, contour candidates), passed to prepare().
  // Throws InputError on an out-of-range index or a negative weight.
  CorrectiveSolver(const Vertices& neutral, const Triangles& triangles, const std::vector<int>& corrective_vertices,
                   const std::vector<int>& fixed_vertices, double laplacian_weight = 1.0,
                   const std::vector<int>& constrained_hint = {});
  ~CorrectiveSolver();
  CorrectiveSolver(const CorrectiveSolver&) = delete;
  CorrectiveSolver& operator=(const CorrectiveSolver&) = delete;

  // Caches the block of N^-1 for these mesh vertices (one back-substitution per new one); vertices
  // that are not free (fixed, non-corrective) or already cached are ignored. Not thread-safe: call it
  // before solving from several threads. Throws InputError on an out-of-range index.
  void prepare(const std::vector<int>& mesh_vertices);

  // dV, #V x 3 rig units, zero outside the free corrective vertices. blend: V_blend, #V x 3.
  // Fast path (Woodbury); const and safe to call from several threads at once. Throws InputError on bad
  // input (vertex index, omega, blend size) and std::logic_error when a constraint touches (weight != 0) a
  // free vertex that was not prepare()d.
  Vertices solve(const Vertices& blend, const std::vector<PointConstraint>& constraints) const;
  // References: sparse LDLT of the full 3#free normal matrix, and SparseQR of the stacked system (need no prepare()).
  Vertices solve_direct(const Vertices& blend, const std::vector<PointConstraint>& constraints) const;
  Vertices solve_qr(const Vertices& blend, const std::vector<PointConstraint>& constraints) const;

  int free_count() const { return static_cast<int>(free_vertices_.size()); }
  int cached_count() const { return static_cast<int>(slot_vertex_.size()); }

 private:
  // One scalar least-squares row, weight folded in: (q . x - b)^2, x = sum_k beta_k (free vertex free_k's dV).
  struct Row {
    std::array<int, 3> free{};  // free indices
    std::array<double, 3> beta{};
    int count = 0;
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    double b = 0.0;
  };
  std::vector<Row> rows_of(const Vertices& blend, const std::vector<PointConstraint>& constraints) const;
  Eigen::SparseMatrix<double> stacked_regularizer() const;  // [sqrt(w_L) K; sqrt(eps) D], (#C + #damped) x #free
  Vertices scatter(const Eigen::MatrixXd& free_dv) const;  // #free x 3 -> #V x 3

  int vertex_count_ = 0;
  double laplacian_weight_ = 1.0;
  double damping_ = 0.0;
  std::vector<int> free_vertices_;  // free index -> mesh vertex
  std::vector<int> free_index_;     // mesh vertex -> free index, -1 when held
  std::vector<int> damped_;         // free indices in pieces without a fixed vertex
  Eigen::SparseMatrix<double> laplacian_free_;  // K: #C x #free
  Eigen::SparseMatrix<double> normal_;          // N = w_L K^T K + eps D^T D: #free x #free
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;
  std::vector<int> slot_of_;     // free index -> slot in gram_, -1 when not cached
  std::vector<int> slot_vertex_;  // slot -> free index
  Eigen::MatrixXd gram_;          // G = (N^-1)[slots, slots]
};

}  // namespace oris
