// Step 1 of the solve for one frame (paper section 4.3, eq. 3): the blendshape weights that best fit
// the frame's point constraints (markers, bundles, contours: all PointConstraint) within the rig
// description's weight bounds, solved exactly (solve_bounded_least_squares), warm-started from the
// previous frame, optionally smoothed: + smooth |w - w_prev|^2 (--smooth, 0 = off). Weights are
// unitless, meshes in rig units. fit() is const: frames may be fitted at once on one BlendshapeFit.
// Errors: InputError for an unknown --exclude-shapes name, std::invalid_argument for mis-sized inputs.
// docs/solve.md, "Step 1: the bounded fit".
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/importer/solve/bounded_least_squares.h"
#include "oris/importer/solve/point_constraints.h"

namespace oris::importer {

// The "file" of an InputError about a solve option; its path is the option's field ("threads",
// "contour_iterations", "fit.markers", "exclude_shapes"), which the command line maps to its flag.
inline const std::string kSolveOptionsSource = "solve options";

// Indices of the rig's shapes minus `excluded` (names), in rig order. Throws
// InputError(file, "exclude_shapes", ...) for a name the rig does not have.
std::vector<int> shape_subset(const BlendshapeRig& rig, const std::vector<std::string>& excluded,
                              const std::string& file = kSolveOptionsSource);

struct BlendshapeFitOptions {
  double smooth = 0.0;          // lambda: weight of |w - w_prev|^2 (weights are unitless)
  bool divide_by_depth = true;  // scale pixel rows by 1 / depth of the point on the previous frame's mesh
  // + ridge * mean(diag(A^T A)) |w|^2: makes the minimizer unique when no constraint sees a shape (it
  // then stays 0 instead of keeping whatever the warm start held), so a frame's result does not depend on
  // the frames solved before it. 1e-9 moves a well-posed solution by about 1e-9 relative.
  double ridge = 1e-9;
  // The weights (#S, whole rig) of the mesh the pixel rows' depths come from; null: `previous`.
  const Eigen::VectorXd* depth_weights = nullptr;
};

struct BlendshapeFitResult {
  Eigen::VectorXd weights;         // #S (whole rig), excluded shapes 0
  std::vector<BoundState> active;  // #subset: the bound each subset weight sits on (warm start of the next frame)
  int iterations = 0;              // active-set solves
  double energy = 0.0;             // sum omega |c|^2 at the solution (rows as weighted in the fit), + smoothing
};

// The per-shot part of step 1: the subset's bounds and its shapes at the constrainable vertices.
class BlendshapeFit {
 public:
  // `shapes`: the subset (shape_subset); `vertices`: every vertex a constraint may touch
  // (constrainable_vertices(desc)).
  BlendshapeFit(const BlendshapeRig& rig, const RigDescription& desc, std::vector<int> shapes,
                const std::vector<int>& vertices);

  // One frame. `previous` (#S, whole rig; empty = all 0) is the previous frame's weights: the warm
  // start, the smoothing target and the depth reference; `previous_active` (#subset, may be empty) its
  // active set. `constraints` is taken by value: their inverse depths are set here when
  // options.divide_by_depth.
  BlendshapeFitResult fit(std::vector<PointConstraint> constraints, const Eigen::VectorXd& previous,
                          const std::vector<BoundState>& previous_active, const BlendshapeFitOptions& options) const;

  const GatheredShapes& gathered() const { return gathered_; }
  const Eigen::VectorXd& lower() const { return lo_; }  // #subset
  const Eigen::VectorXd& upper() const { return hi_; }  // #subset
  int rig_shape_count() const { return rig_shape_count_; }

 private:
  GatheredShapes gathered_;
  Eigen::VectorXd lo_, hi_;
  int rig_shape_count_ = 0;
};

}  // namespace oris::importer
