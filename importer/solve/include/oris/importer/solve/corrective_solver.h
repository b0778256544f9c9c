// CorrectiveSolver: step 2 of the solve (paper section 4.3, eq. 4), the out-of-subspace corrective dV on
// top of the blendshape fit V_blend: min w_L ||L dV||^2 + sum_c omega_c ||r_c(V_blend + dV)||^2, with L the
// cotangent Laplacian of the neutral among the corrective vertices, r_c the point constraints
// (point_constraints.h), dV = 0 on fixed and non-corrective vertices. Units: rig units, #V x 3.
// Threads: after construction and prepare(), solve(), solve_direct() and solve_qr() are const and may run
// on several threads at once; prepare() must not run during a solve. Errors: InputError on bad input,
// std::logic_error for a constraint on a vertex not prepare()d. The factored normal matrix, the Woodbury
// solve and the damping: docs/solve.md, "Step 2: the corrective".
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <array>
#include <memory>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/solve/point_constraints.h"

namespace oris::importer {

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

}  // namespace oris::importer
