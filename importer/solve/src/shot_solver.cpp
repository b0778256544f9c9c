#include "oris/importer/solve/shot_solver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/error_summary.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/parallel_for.h"
#include "oris/importer/solve/eyelid_cornea.h"
#include "oris/importer/solve/point_constraints.h"

namespace oris::importer {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void require_weight(double value, const std::string& option) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw InputError(kSolveOptionsSource, option, "expected a finite weight >= 0, got " + message_number(value));
}

// Copies of `constraints` with every omega set to `omega` (0: none).
std::vector<PointConstraint> weighted(const std::vector<PointConstraint>& constraints, double omega) {
  if (omega == 0.0) return {};
  std::vector<PointConstraint> out = constraints;
  for (PointConstraint& c : out) c.omega = omega;
  return out;
}

void append(std::vector<PointConstraint>& to, const std::vector<PointConstraint>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// `frame` without the held-out markers (2D and bundles), and the held-out 2D dots alone.
void split_holdout(const CaptureFrame& frame, const std::set<std::string>& holdout, CaptureFrame& kept,
                   CaptureFrame& held) {
  kept = frame;
  held = CaptureFrame{};
  held.frame = frame.frame;
  for (auto& [camera, dots] : kept.markers)
    for (auto it = dots.begin(); it != dots.end();)
      if (holdout.count(it->first)) {
        held.markers[camera][it->first] = it->second;
        it = dots.erase(it);
      } else {
        ++it;
      }
  for (auto it = kept.bundles.begin(); it != kept.bundles.end();)
    it = holdout.count(it->first) ? kept.bundles.erase(it) : std::next(it);
}

bool tracks_anything(const CaptureFrame& frame, bool use_curves) {
  for (const auto& [camera, dots] : frame.markers)
    if (!dots.empty()) return true;
  if (!frame.bundles.empty()) return true;
  return use_curves && !frame.curves.empty();
}

// scale: units per constraint_errors unit (1 for pixels, unit_m * 1000 for millimetres).
ResidualSummary summarize(const std::vector<PointConstraint>& constraints, const Vertices& mesh, double scale) {
  ResidualSummary s;
  if (constraints.empty()) return s;
  const Eigen::VectorXd scaled = constraint_errors(constraints, mesh) * scale;
  std::vector<double> errors(scaled.data(), scaled.data() + scaled.size());
  const ErrorSummary e = summarize_errors(errors);
  s.count = static_cast<int>(e.count);
  s.rms = e.rms;
  s.max = e.max;
  return s;
}

}  // namespace

double image_scale(const std::vector<Camera>& cameras, const Vertices& mesh) {
  if (cameras.empty() || mesh.rows() == 0) return 1.0;
  const Eigen::Vector3d centre = 0.5 * (mesh.colwise().minCoeff() + mesh.colwise().maxCoeff()).transpose();
  const double step = 1e-3 * std::max((mesh.colwise().maxCoeff() - mesh.colwise().minCoeff()).maxCoeff(), 1e-12);
  double sum = 0.0;
  int count = 0;
  for (const Camera& camera : cameras) {
    const Eigen::Vector3d h = camera.projection * centre.homogeneous();
    if (!(h.z() != 0.0)) continue;
    // The image moves by sqrt(sum over 3 axes of |d pixel|^2 / 2): the two axes across the view count, the
    // one along it hardly does.
    double squares = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d moved = camera.projection * (centre + step * Eigen::Vector3d::Unit(axis)).homogeneous();
      squares += (moved.head<2>() / moved.z() - h.head<2>() / h.z()).squaredNorm();
    }
    sum += std::sqrt(0.5 * squares) / step;
    ++count;
  }
  return count > 0 && sum > 0.0 && std::isfinite(sum) ? sum / count : 1.0;
}

// One frame between step 1 and step 2: its result so far and its constraints by kind (omega 1).
struct ShotSolver::Step2Job {
  FrameSolve result;
  Vertices blend;                       // #V x 3, V_blend
  std::vector<PointConstraint> markers;  // 2D dots used
  std::vector<PointConstraint> bundles;
  std::vector<PointConstraint> lips;     // 2D lip contour points
  std::vector<PointConstraint> lids_2d;  // 2D lid contour points (step 1)
  std::vector<PointConstraint> lids_3d;  // lid contour points on the cornea (step 2)
  std::vector<PointConstraint> holdout;  // withheld dots, measured only
};

ShotSolver::ShotSolver(const BlendshapeRig& rig, const RigDescription& desc, const Capture& capture,
                       SolveOptions options, const std::string& capture_file)
    : rig_(rig), desc_(desc), capture_(capture), options_(std::move(options)), capture_file_(capture_file) {
  if (options_.contour_iterations < 1)
    throw InputError(kSolveOptionsSource, "contour_iterations", "expected at least 1 iteration");
  if (options_.threads < 1) throw InputError(kSolveOptionsSource, "threads", "expected at least 1 thread");
  require_weight(options_.smooth, "smooth");
  require_weight(options_.ridge, "ridge");
  require_weight(options_.fit.markers, "fit.markers");
  require_weight(options_.fit.curves, "fit.curves");
  require_weight(options_.fit.bundles, "fit.bundles");
  require_weight(options_.corrective.laplacian, "corrective.laplacian");
  require_weight(options_.corrective.markers, "corrective.markers");
  require_weight(options_.corrective.bundles, "corrective.bundles");
  require_weight(options_.corrective.curves, "corrective.curves");
  require_weight(options_.corrective.lids, "corrective.lids");
  for (const std::string& name : options_.holdout_markers) {
    const bool known = std::any_of(desc.markers.begin(), desc.markers.end(),
                                   [&](const MarkerPoint& m) { return m.name == name; });
    if (!known) throw InputError(kSolveOptionsSource, "holdout_markers", "expected marker names of the rig, got \"" + name + "\"");
  }
  holdout_.insert(options_.holdout_markers.begin(), options_.holdout_markers.end());
  validate_capture(capture, capture_file);
  validate_capture_against_rig(capture, desc, capture_file);

  image_scale_ = oris::importer::image_scale(capture.cameras, rig.neutral);
  square_scale_ = image_scale_ * image_scale_;
  shapes_ = shape_subset(rig, options_.exclude_shapes);
  const std::vector<int> constrainable = constrainable_vertices(desc);
  fit_ = std::make_unique<BlendshapeFit>(rig, desc, shapes_, constrainable);
  if (options_.contours) contour_setup_ = make_contour_setup(rig.neutral, rig.triangles, desc);

  std::vector<int> corrective;
  if (desc.corrective_vertices) {
    corrective = *desc.corrective_vertices;
  } else {
    corrective.resize(static_cast<size_t>(rig.vertex_count()));
    for (int v = 0; v < rig.vertex_count(); ++v) corrective[static_cast<size_t>(v)] = v;
  }
  std::sort(corrective.begin(), corrective.end());
  corrective.erase(std::unique(corrective.begin(), corrective.end()), corrective.end());
  const std::set<int> fixed(desc.fixed_vertices.begin(), desc.fixed_vertices.end());
  for (int v : corrective)
    if (!fixed.count(v)) corrective_vertices_.push_back(v);
  if (options_.correctives)
    corrective_ = std::make_unique<CorrectiveSolver>(rig.neutral, rig.triangles, corrective, desc.fixed_vertices,
                                                     options_.corrective.laplacian * square_scale_, constrainable);
}

ShotSolver::~ShotSolver() = default;

namespace {

// A shot's state before its first solved frame: zero weights on the neutral, no contour choices, no corrective.
void start_shot(ShotState& state, const BlendshapeRig& rig, size_t corrective_count) {
  state.weights = Eigen::VectorXd::Zero(rig.shape_count());
  state.active.clear();
  state.blend = rig.neutral;
  state.choices.clear();
  state.first_choices.clear();
  state.corrective = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(corrective_count), 3);
}

// Step 1's markers and bundles, weighted (the bundles in squared pixels).
std::vector<PointConstraint> fit_points(const std::vector<PointConstraint>& markers,
                                        const std::vector<PointConstraint>& bundles, const FitWeights& fit,
                                        double square_scale) {
  std::vector<PointConstraint> points = weighted(markers, fit.markers);
  append(points, weighted(bundles, fit.bundles * square_scale));
  return points;
}

// One round's contour correspondence: candidates chosen on choice_mesh, chains projected on
// projection_mesh; its points split into the 2D lip and lid constraints.
ContourCorrespondence round_contours(const ContourSetup& setup, const Capture& capture, const CaptureFrame& frame,
                                     const Vertices& choice_mesh, const ContourChoices& choices,
                                     const ContourChoices* fixed, const Vertices* projection_mesh,
                                     const std::string& capture_file, std::vector<PointConstraint>& lips_2d,
                                     std::vector<PointConstraint>& lids_2d) {
  ContourOptions contour_options;
  contour_options.weight = 1.0;
  contour_options.fixed = fixed;
  contour_options.projection_mesh = projection_mesh;
  ContourCorrespondence correspondence =
      contour_correspondence(setup, capture.cameras, frame, choice_mesh, choices, contour_options, capture_file);
  std::vector<ContourPointConstraint> lips, lids;
  for (const ContourPointConstraint& p : correspondence.points)
    (p.contour.rfind("lid_", 0) == 0 ? lids : lips).push_back(p);
  lips_2d = as_point_constraints(lips, capture.cameras);
  lids_2d = as_point_constraints(lids, capture.cameras);
  return correspondence;
}

// Step 2's lip targets: the same candidates, matched again on this frame's fit (nearer the result
// than V_0, so the arc-length correspondence is truer).
std::vector<PointConstraint> step2_lips(const ContourSetup& setup, const Capture& capture, const CaptureFrame& frame,
                                        const Vertices& blend, const ContourChoices& choices,
                                        const std::string& capture_file) {
  ContourOptions contour_options;
  contour_options.weight = 1.0;
  contour_options.fixed = &choices;
  contour_options.lids = false;
  const ContourCorrespondence correspondence =
      contour_correspondence(setup, capture.cameras, frame, blend, choices, contour_options, capture_file);
  return as_point_constraints(correspondence.points, capture.cameras);
}

// Step 2's lid targets: the lid contour points on the cornea, on this frame's fit.
std::vector<PointConstraint> step2_lids(const ContourSetup& setup, const RigDescription& desc, const Capture& capture,
                                        const CaptureFrame& frame, const Vertices& blend, const ContourChoices& choices,
                                        const std::string& capture_file) {
  EyelidOptions lid_options;
  lid_options.weight = 1.0;
  return as_point_constraints(
      eyelid_cornea_constraints(setup, desc, capture.cameras, frame, blend, choices, lid_options, capture_file));
}

// The state the next frame starts from: this frame's fit, pose and contour choices (the first frame's
// choices kept with --fixed-contours).
void advance_state(ShotState& state, const BlendshapeFitResult& fit, const Vertices& blend,
                   const ContourChoices& choices, bool fixed_contours) {
  state.started = true;
  state.weights = fit.weights;
  state.active = fit.active;
  state.blend = blend;
  state.choices = choices;
  if (fixed_contours && state.first_choices.empty()) state.first_choices = choices;
}

}  // namespace

void ShotSolver::solve_step1(const CaptureFrame& raw_frame, ShotState& state, Step2Job& job) const {
  const Clock::time_point start = Clock::now();
  FrameSolve& r = job.result;
  r.frame = raw_frame.frame;
  if (!state.started) start_shot(state, rig_, corrective_vertices_.size());

  // Without held-out markers the frame is used as it is, not copied.
  CaptureFrame kept, held;
  if (!holdout_.empty()) {
    split_holdout(raw_frame, holdout_, kept, held);
    job.holdout = frame_point_constraints(capture_, held, desc_, 1.0, 0.0, capture_file_);
  }
  const CaptureFrame& frame = holdout_.empty() ? raw_frame : kept;

  if (!tracks_anything(frame, options_.contours)) {
    r.carried = true;
    r.weights = state.weights;
    job.blend = state.blend;
    r.times.constraints_ms = ms_since(start);
    return;
  }

  for (PointConstraint& c : frame_point_constraints(capture_, frame, desc_, 1.0, 1.0, capture_file_))
    (c.target == PointTarget::pixel ? job.markers : job.bundles).push_back(c);

  const ContourChoices* fixed =
      options_.fixed_contours && !state.first_choices.empty() ? &state.first_choices : nullptr;
  ContourChoices choices = state.choices;
  BlendshapeFitResult fit;
  BlendshapeFitOptions fit_options;
  fit_options.smooth = options_.smooth;
  fit_options.ridge = options_.ridge;

  // The candidates are chosen on the previous frame's mesh (paper 4.2); the chosen chains are projected
  // on, and the pixel rows' depths taken from, this frame's fit to the markers and bundles alone, so a
  // frame depends on the ones before it only through the discrete choice (and --smooth).
  const Vertices* choice_mesh = &state.blend;
  const Vertices* projection_mesh = &state.blend;
  Vertices marker_mesh;
  Eigen::VectorXd depth_weights = state.weights;
  std::vector<PointConstraint> step0 = fit_points(job.markers, job.bundles, options_.fit, square_scale_);
  if (options_.contours && !step0.empty()) {
    const Clock::time_point stage = Clock::now();
    const BlendshapeFitResult marker_fit = fit_->fit(std::move(step0), state.weights, state.active, fit_options);
    r.fit_iterations += marker_fit.iterations;
    depth_weights = marker_fit.weights;
    marker_mesh = rig_.evaluate(marker_fit.weights);
    projection_mesh = &marker_mesh;
    r.times.fit_ms += ms_since(stage);
  }

  const int rounds = options_.contours ? options_.contour_iterations : 1;
  for (int round = 0; round < rounds; ++round) {
    Clock::time_point stage = Clock::now();
    if (options_.contours) {
      const ContourCorrespondence correspondence =
          round_contours(contour_setup_, capture_, frame, *choice_mesh, choices, fixed, projection_mesh,
                         capture_file_, job.lips, job.lids_2d);
      choices = correspondence.choices;
      r.contour_choices = correspondence.report;
      r.contour_iterations = round + 1;
    }
    r.times.constraints_ms += ms_since(stage);

    stage = Clock::now();
    std::vector<PointConstraint> step1 = fit_points(job.markers, job.bundles, options_.fit, square_scale_);
    append(step1, weighted(job.lips, options_.fit.curves));
    append(step1, weighted(job.lids_2d, options_.fit.curves));
    // The warm start and smoothing target are the previous frame's in every round.
    fit_options.depth_weights = &depth_weights;
    BlendshapeFitResult next = fit_->fit(std::move(step1), state.weights, state.active, fit_options);
    r.fit_iterations += next.iterations;
    fit = std::move(next);
    job.blend = rig_.evaluate(fit.weights);
    // Further rounds choose, project and take depths on this round's fit.
    depth_weights = fit.weights;
    choice_mesh = &job.blend;
    projection_mesh = &job.blend;
    r.times.fit_ms += ms_since(stage);
  }
  r.weights = fit.weights;

  if (options_.contours && options_.correctives && !job.lips.empty()) {
    const Clock::time_point stage = Clock::now();
    job.lips = step2_lips(contour_setup_, capture_, frame, job.blend, choices, capture_file_);
    r.times.constraints_ms += ms_since(stage);
  }
  if (options_.contours && options_.correctives && options_.corrective.lids > 0.0) {
    const Clock::time_point stage = Clock::now();
    job.lids_3d = step2_lids(contour_setup_, desc_, capture_, frame, job.blend, choices, capture_file_);
    r.times.constraints_ms += ms_since(stage);
  }

  advance_state(state, fit, job.blend, choices, options_.fixed_contours);
}

void ShotSolver::solve_step2(Step2Job& job) const {
  FrameSolve& r = job.result;
  if (r.carried) return;  // filled in frame order by solve()
  const Clock::time_point start = Clock::now();
  const auto c = static_cast<Eigen::Index>(corrective_vertices_.size());
  r.corrective = Eigen::MatrixXd::Zero(c, 3);
  r.mesh = job.blend;
  if (corrective_) {
    std::vector<PointConstraint> step2 = weighted(job.markers, options_.corrective.markers);
    append(step2, weighted(job.bundles, options_.corrective.bundles * square_scale_));
    append(step2, weighted(job.lips, options_.corrective.curves));
    append(step2, weighted(job.lids_3d, options_.corrective.lids * square_scale_));
    set_inverse_depths(step2, job.blend);
    const Vertices dv = corrective_->solve(job.blend, step2);
    for (Eigen::Index i = 0; i < c; ++i) r.corrective.row(i) = dv.row(corrective_vertices_[static_cast<size_t>(i)]);
    r.mesh += dv;
  }
  r.times.corrective_ms = ms_since(start);

  const Clock::time_point measure_start = Clock::now();
  r.fit_residuals = measure(job, job.blend);
  r.final_residuals = corrective_ ? measure(job, r.mesh) : r.fit_residuals;
  r.times.measure_ms = ms_since(measure_start);
}

FrameResiduals ShotSolver::measure(const Step2Job& job, const Vertices& mesh) const {
  const double mm = desc_.unit_m * 1000.0;
  FrameResiduals out;
  out.markers_px = summarize(job.markers, mesh, 1.0);
  out.lip_curves_px = summarize(job.lips, mesh, 1.0);
  out.lid_curves_px = summarize(job.lids_2d, mesh, 1.0);
  out.lids_3d_mm = summarize(job.lids_3d, mesh, mm);
  out.bundles_mm = summarize(job.bundles, mesh, mm);
  out.holdout_px = summarize(job.holdout, mesh, 1.0);
  return out;
}

void ShotSolver::solve(int first_frame, int last_frame, ShotState& state,
                       const std::function<void(FrameSolve&)>& sink, int emit_from) {
  solve(first_frame, last_frame, state, sink, emit_from, [this](int number) -> const CaptureFrame* {
    const auto it = std::lower_bound(capture_.frames.begin(), capture_.frames.end(), number,
                                     [](const CaptureFrame& f, int n) { return f.frame < n; });
    return it != capture_.frames.end() && it->frame == number ? &*it : nullptr;
  });
}

void ShotSolver::solve(int first_frame, int last_frame, ShotState& state,
                       const std::function<void(FrameSolve&)>& sink, int emit_from, const FrameLookup& frames) {
  if (first_frame > last_frame) return;
  const size_t batch = options_.threads == 1 ? 1 : static_cast<size_t>(options_.threads) * 4;
  std::vector<Step2Job> jobs;
  for (long long first = first_frame; first <= last_frame; first += static_cast<long long>(batch)) {
    const size_t count = static_cast<size_t>(std::min<long long>(static_cast<long long>(batch), last_frame - first + 1));
    jobs.assign(count, Step2Job{});
    for (size_t i = 0; i < count; ++i) {
      const int number = static_cast<int>(first + static_cast<long long>(i));
      const CaptureFrame* listed = frames(number);
      CaptureFrame untracked;
      untracked.frame = number;
      solve_step1(listed ? *listed : untracked, state, jobs[i]);
    }

    // A step 2 that throws on a worker is rethrown here, on the caller's thread.
    parallel_for(static_cast<int>(count), options_.threads, [&](int i) { solve_step2(jobs[static_cast<size_t>(i)]); });

    for (size_t i = 0; i < count; ++i) {
      FrameSolve& r = jobs[i].result;
      if (r.carried) {
        r.corrective = state.corrective;
        r.mesh = jobs[i].blend;
        for (Eigen::Index k = 0; k < r.corrective.rows(); ++k)
          r.mesh.row(corrective_vertices_[static_cast<size_t>(k)]) += r.corrective.row(k);
        r.final_residuals.holdout_px = summarize(jobs[i].holdout, r.mesh, 1.0);
        r.fit_residuals.holdout_px = r.final_residuals.holdout_px;
      }
      // Inputs are checked for finite, bounded values; this catches what they can still do together (a
      // marker far from where its camera can see it, say) before it reaches the clip.
      if (!r.weights.allFinite() || !r.corrective.allFinite() || !r.mesh.allFinite())
        throw InputError(capture_file_, "frame " + std::to_string(r.frame),
                         "a frame the solve can fit: its markers, bundles and curves gave non-finite weights or "
                         "correctives (check them against the cameras' projections)");
      state.corrective = r.corrective;
      if (r.frame >= emit_from) sink(r);
    }
  }
}

}  // namespace oris::importer
