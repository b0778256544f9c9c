// Point constraints of the solver (paper section 4.1): a barycentric skin point x = sum_k b_k V[v_k]
// pulled towards a pixel through a camera (eq. 1, 2 algebraic rows, times inverse_depth) or towards a
// rig-space point (eq. 2, 3 rows), each row times sqrt(omega): linear in V, hence in the blendshape
// weights (A w = b). Markers, contour points, bundles and lid points all become PointConstraint.
// Units: pixels, rig units, inverse_depth in 1 / rig units. Plain functions of their arguments (safe to
// call concurrently); errors are InputError naming the capture file, std::out_of_range for a vertex not
// gathered. The rows and the depth scaling: docs/solve.md, "Point constraints and units".
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

enum class PointTarget { pixel, point3d };

struct PointConstraint {
  std::array<int, 3> vertices{0, 0, 0};      // mesh vertex indices; a slot with weight 0 is unused
  std::array<double, 3> weights{0, 0, 0};    // barycentric weights of the skin point
  PointTarget target = PointTarget::pixel;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();        // pixel target, pixels (pixel only)
  Projection projection = Projection::Zero();             // the camera's 3x4 projection (pixel only)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        // rig-space target, rig units (point3d only)
  double omega = 1.0;                                     // energy weight, >= 0
  double inverse_depth = 1.0;                             // pixel only: row scale, 1 / rig units
};

// A 2D constraint (eq. 1) on the skin point sum_k weights[k] V[vertices[k]].
PointConstraint pixel_constraint(const std::array<int, 3>& vertices, const std::array<double, 3>& weights,
                                 const Eigen::Vector2d& pixel, const Projection& projection, double omega = 1.0);
// A 3D constraint (eq. 2).
PointConstraint point_constraint(const std::array<int, 3>& vertices, const std::array<double, 3>& weights,
                                 const Eigen::Vector3d& point, double omega = 1.0);

// 2 for a pixel constraint, 3 for a 3D one.
inline int row_count(const PointConstraint& c) { return c.target == PointTarget::pixel ? 2 : 3; }
int row_count(const std::vector<PointConstraint>& constraints);

// The constraint's skin point on `vertices` (#V x 3, rig units).
Eigen::Vector3d skin_point(const Vertices& vertices, const PointConstraint& c);

// The rows of one constraint as an affine function of its skin point x: residual = (a x + c) * scale,
// where `a` is rows x 3, `c` rows x 1, scale = sqrt(omega) (* inverse_depth for pixels).
struct ConstraintRows {
  Eigen::Matrix<double, 3, 3> a = Eigen::Matrix3d::Zero();  // top row_count() rows used
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int rows = 0;
};
ConstraintRows constraint_rows(const PointConstraint& c);

// Stacked residual rows exactly as the fit weighs them (sum of rows: 2 or 3 per constraint, in order):
// |r|^2 is the fit energy. Pixel rows are algebraic (eq. 1) times inverse_depth; 3D rows rig units.
Eigen::VectorXd algebraic_residuals(const std::vector<PointConstraint>& constraints, const Vertices& vertices);

// Per constraint, the unweighted geometric error: reprojection distance in pixels for a pixel
// constraint (infinity when the point is not in front of the camera), distance in rig units for 3D.
Eigen::VectorXd constraint_errors(const std::vector<PointConstraint>& constraints, const Vertices& vertices);

// Sets each pixel constraint's inverse_depth to 1 / w of its skin point on `reference` (#V x 3, the
// previous frame's mesh). A point not in front of the camera (w <= 0) keeps its inverse_depth.
void set_inverse_depths(std::vector<PointConstraint>& constraints, const Vertices& reference);

// The frame's tracked markers and bundles as constraints: one pixel constraint per (camera, marker)
// observation with omega_markers, one 3D constraint per bundle with omega_bundles (0 skips that kind).
// Throws InputError naming `file` when a camera or marker name is unknown to `capture` / `desc`.
std::vector<PointConstraint> frame_point_constraints(const Capture& capture, const CaptureFrame& frame,
                                                     const RigDescription& desc, double omega_markers,
                                                     double omega_bundles, const std::string& file);

// Every vertex a point constraint of this rig description can touch: the markers' triangles and all
// candidate edge-contour vertices, sorted, unique. Gather these once per shot (GatheredShapes).
std::vector<int> constrainable_vertices(const RigDescription& desc);

// The neutral and the deltas of a subset of the rig's shapes at a few vertices, gathered once per
// shot so a frame's linear system costs O(constraints x shapes), not O(vertices).
class GatheredShapes {
 public:
  // `shapes`: indices into rig.deltas (the subset, in solve order); `vertices`: the vertices to gather.
  // Throws std::out_of_range for an index outside the rig.
  GatheredShapes(const BlendshapeRig& rig, std::vector<int> shapes, const std::vector<int>& vertices);

  int shape_count() const { return static_cast<int>(shapes_.size()); }
  const std::vector<int>& shapes() const { return shapes_; }
  bool has_vertex(int v) const { return v >= 0 && v < static_cast<int>(local_.size()) && local_[static_cast<size_t>(v)] >= 0; }

  // The constraint's skin point as x(w) = x0 + X w: x0 (3, rig units) and X (3 x #subset).
  // Throws std::out_of_range when one of its vertices (weight != 0) was not gathered.
  void point_basis(const PointConstraint& c, Eigen::Vector3d& x0, Eigen::Matrix<double, 3, Eigen::Dynamic>& X) const;
  // x(w) for subset weights w (#subset).
  Eigen::Vector3d point_at(const PointConstraint& c, const Eigen::VectorXd& subset_weights) const;

 private:
  std::vector<int> shapes_;
  std::vector<int> local_;  // #V: row of a gathered vertex, -1 elsewhere
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> neutral_;                 // #G x 3
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> deltas_;     // 3 #G x #subset
  int local_row(int v) const;
};

// The constraints as A w = b in the subset weights: A is rows x #subset, b rows (same rows and
// weighting as algebraic_residuals: residual = A w - b).
struct LinearRows {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};
LinearRows linear_rows(const std::vector<PointConstraint>& constraints, const GatheredShapes& gathered);

// Sets inverse depths from the mesh of subset weights `subset_weights` (set_inverse_depths on the
// gathered vertices only).
void set_inverse_depths(std::vector<PointConstraint>& constraints, const GatheredShapes& gathered,
                        const Eigen::VectorXd& subset_weights);

}  // namespace oris::importer
