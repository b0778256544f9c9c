// The whole solve of a shot (paper section 4), frame by frame:
//
//   for each frame f, starting from the state frame f-1 left (weights, active set, its blendshape mesh
//   V_prev, contour choices):
//     0. a fit to the markers (and bundles) alone, V_0;
//     1. contour correspondence (solve_contour_correspondence.h): each curve's candidate is the one with
//        the most silhouette edges on V_prev (paper 4.2), its chain projected on V_0 for the arc-length
//        correspondence -> 2D point constraints; with --contour-iterations N > 1 it is redone on this
//        frame's fit N-1 times. Pixel rows are divided by their depth on V_0;
//     2. step 1, eq. 3: the bounded blendshape fit to 2D markers and 2D curves (omega 1.0 each; bundles
//        are off in step 1 by default, as in the paper), warm-started from frame f-1 -> w, V_blend;
//     3. step 2, eq. 4: the corrective dV on V_blend: 2D markers (1.0), 2D lip curves (0.5), 3D lid
//        curves cast onto the cornea (0.5), bundles (1.0) and the cotangent Laplacian (1.0), the fixed
//        border held.
//   A frame with nothing tracked (no marker, bundle or curve) carries frame f-1's result and is flagged.
//
// Step 2 depends only on its own frame's fit, so it runs on `threads` threads across frames while step
// 1 runs in frame order; the results are bit-identical for every thread count. A frame depends on the
// frames before it through the discrete candidate choice, step 1's warm start (which does not change
// its unique minimizer), V_0's depths (a weak, fast-decaying effect) and --smooth: solving a chunk
// after a pre-roll of a few frames reproduces the whole-shot run (without --smooth).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "oris/importer/blendshape_rig.h"
#include "oris/importer/capture.h"
#include "oris/importer/rig_description.h"
#include "oris/importer/solve_blendshape_fit.h"
#include "oris/importer/solve_bounded_least_squares.h"
#include "oris/importer/solve_contour_correspondence.h"
#include "oris/importer/solve_corrective.h"

namespace oris {

// Pixels per rig unit at the centre of `mesh`'s bounding box, the mean over the cameras (1 without
// cameras). The solver expresses its 3D energies (bundles, lids on the cornea, the Laplacian) in pixels by
// multiplying their weights by its square, so the weights mean the same for a rig in centimetres or in
// metres and 3D terms weigh against the 2D ones as the paper's do (ICT-FaceKit in the default helmet
// cameras: about 50 px per cm).
double image_scale(const std::vector<Camera>& cameras, const Vertices& mesh);

// Energy weights of step 1 (eq. 3); 0 leaves a kind out.
struct FitWeights {
  double markers = 1.0;  // 2D markers
  double curves = 1.0;   // 2D lip and lid curves
  double bundles = 0.0;  // 3D bundles (not in the paper's step 1)
};

struct SolveOptions {
  bool contours = true;           // false: --no-contours (markers and bundles only, both steps)
  bool fixed_contours = false;    // --fixed-contours: keep the first solved frame's candidate choices
  bool correctives = true;        // false: --no-correctives (step 1 only)
  int contour_iterations = 1;     // correspondence + fit rounds per frame, >= 1
  std::vector<std::string> exclude_shapes;   // --exclude-shapes: solve with the rest of the rig
  std::vector<std::string> holdout_markers;  // --holdout-markers: withheld from both steps, only measured
  double smooth = 0.0;            // --smooth: lambda |w - w_prev|^2 in step 1
  double ridge = 1e-3;            // --weight-ridge: step 1's ridge on |w|^2, relative (BlendshapeFitOptions::ridge)
  FitWeights fit;
  CorrectiveWeights corrective;   // step 2 (eq. 4)
  int threads = 1;                // step-2 worker threads, >= 1
};

// What one frame hands to the next.
struct ShotState {
  bool started = false;            // false: nothing solved yet (weights 0, neutral mesh)
  Eigen::VectorXd weights;         // #S, the last solved frame's
  std::vector<BoundState> active;  // #subset, its active set (warm start)
  Vertices blend;                  // #V x 3 rig units: its blendshape mesh, where contours are chosen
  ContourChoices choices;          // its contour choices (ties keep them)
  ContourChoices first_choices;    // --fixed-contours: the first solved frame's
  Eigen::MatrixXd corrective;      // #C x 3 rig units, its corrective (carried onto empty frames)
};

// Residuals of one constraint kind on one mesh: 2D kinds in pixels, 3D kinds in millimetres.
struct ResidualSummary {
  int count = 0;     // constraints (observations) measured
  double rms = 0.0;  // root mean square
  double max = 0.0;
};

struct FrameResiduals {
  ResidualSummary markers_px;      // tracked dots used by the solve, reprojection distance
  ResidualSummary lip_curves_px;   // lip contour vertices to their curve targets
  ResidualSummary lid_curves_px;   // lid contour vertices to their 2D curve targets
  ResidualSummary lids_3d_mm;      // lid contour vertices to their cornea targets
  ResidualSummary bundles_mm;      // bundles
  ResidualSummary holdout_px;      // --holdout-markers dots (not used by the solve)
};

// Milliseconds spent on one frame, per stage (wall clock, the thread that ran it).
struct StageTimes {
  double constraints_ms = 0.0;  // markers, bundles, contour correspondence (all iterations), lids on the cornea
  double fit_ms = 0.0;          // step 1 (all iterations) and evaluating V_blend
  double corrective_ms = 0.0;   // step 2
  double measure_ms = 0.0;      // residuals for the report
};

struct FrameSolve {
  int frame = 0;                // capture frame number
  bool carried = false;         // nothing was tracked: the previous frame's result
  Eigen::VectorXd weights;      // #S, excluded shapes 0
  Eigen::MatrixXd corrective;   // #C x 3 rig units on ShotSolver::corrective_vertices() (zeros without step 2)
  Vertices mesh;                // #V x 3 rig units: V_blend + dV
  int fit_iterations = 0;       // active-set solves of step 1, summed over contour iterations
  int contour_iterations = 0;   // correspondence rounds done
  std::vector<ContourChoiceReport> contour_choices;  // the candidate per curve and camera
  FrameResiduals fit_residuals;    // on V_blend (after step 1)
  FrameResiduals final_residuals;  // on V_blend + dV
  StageTimes times;
};

class ShotSolver {
 public:
  // Checks the capture against the rig description (cameras, marker and contour names; `capture_file`
  // names it in errors) and builds the per-shot parts: the shape subset's gathered deltas, the contour
  // setup, the corrective's factored Laplacian and its inverse block at every constrainable vertex.
  // Throws InputError for bad options (naming the option) or a capture that does not fit the rig.
  ShotSolver(const BlendshapeRig& rig, const RigDescription& desc, const Capture& capture, SolveOptions options,
             const std::string& capture_file = "capture");
  ~ShotSolver();
  ShotSolver(const ShotSolver&) = delete;
  ShotSolver& operator=(const ShotSolver&) = delete;

  // Solves the capture frame numbers first_frame .. last_frame (inclusive) in order, continuing from
  // `state` (updated), and hands each frame to `sink` in frame order; a number the capture has no entry
  // for is an untracked frame (carried). Frames before emit_from are solved (pre-roll), not emitted.
  void solve(int first_frame, int last_frame, ShotState& state, const std::function<void(FrameSolve&)>& sink,
             int emit_from = std::numeric_limits<int>::min());

  // Where the frames come from instead of the capture's `frames` (a capture read frame by frame,
  // capture_reader.h): the entry for a frame number, or null for an untracked frame. Called with
  // increasing numbers; what it returns is used before the next call. Frames taken this way are checked
  // against the rig by the caller (validate_capture_frame_against_rig).
  using FrameLookup = std::function<const CaptureFrame*(int frame)>;
  void solve(int first_frame, int last_frame, ShotState& state, const std::function<void(FrameSolve&)>& sink,
             int emit_from, const FrameLookup& frames);

  // The vertices the corrective moves (the free ones: corrective minus fixed), increasing: the rows of
  // FrameSolve::corrective.
  const std::vector<int>& corrective_vertices() const { return corrective_vertices_; }
  const std::vector<int>& shapes() const { return shapes_; }  // the subset solved, rig indices
  const SolveOptions& options() const { return options_; }
  double image_scale() const { return image_scale_; }  // pixels per rig unit (oris::image_scale)

 private:
  struct Step2Job;
  void solve_step1(const CaptureFrame& frame, ShotState& state, Step2Job& job) const;
  void solve_step2(Step2Job& job) const;
  FrameResiduals measure(const Step2Job& job, const Vertices& mesh) const;

  const BlendshapeRig& rig_;
  const RigDescription& desc_;
  const Capture& capture_;
  SolveOptions options_;
  std::string capture_file_;
  std::set<std::string> holdout_;  // options_.holdout_markers
  double image_scale_ = 1.0, square_scale_ = 1.0;
  std::vector<int> shapes_;
  std::vector<int> corrective_vertices_;
  std::unique_ptr<BlendshapeFit> fit_;
  ContourSetup contour_setup_;
  std::unique_ptr<CorrectiveSolver> corrective_;
};

}  // namespace oris
