// ShotSolver: the whole solve of a shot (paper section 4), frame by frame from the state the frame before
// left: the marker fit V_0, contour correspondence (candidates chosen on the previous frame's mesh), step 1
// (blendshape_fit.h), lids on the cornea, step 2 (corrective_solver.h); an untracked frame carries
// the one before. Units: rig units (#V x 3 meshes, #C x 3 correctives); residuals in pixels (2D) and mm
// (3D). Threads: solve() runs step 1 in frame order on the calling thread and step 2 on options.threads
// workers, bit-identical for any count; one solve() at a time per ShotSolver. Errors: InputError naming
// the option, or the capture file and JSON path (frame). The frame loop, chunks and pre-roll:
// docs/solve.md, "One frame" and "A shot".
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/importer/solve/blendshape_fit.h"
#include "oris/importer/solve/bounded_least_squares.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/solve/corrective_solver.h"

namespace oris::importer {

// Pixels per rig unit at the centre of `mesh`'s bounding box, the mean over the cameras (1 without
// cameras). The solver multiplies the weights of its 3D energies (bundles, lids on the cornea, the
// Laplacian) by its square, so they are in pixels^2 like the 2D ones (docs/solve.md, "Point constraints
// and units").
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
  double image_scale() const { return image_scale_; }  // pixels per rig unit (oris::importer::image_scale)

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

}  // namespace oris::importer
