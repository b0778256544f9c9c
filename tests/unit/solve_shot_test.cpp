// The frame loop of the solve (ShotSolver) on the procedural face: exact recovery from noise-free
// in-subspace markers, the rig description's bounds, --exclude-shapes, bit-identical results for any
// thread count, chunks with a pre-roll reproducing the whole run, untracked frames carried, partial
// tracks, bad input, held-out markers, correctives, --fixed-contours.
//
// Captures where exactness matters are built here: every marker's skin point of rig.evaluate(truth)
// projected through each camera (pixels). Where curves are needed, oris::synth renders a few frames.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "oris/importer/core/input_error.h"
#include "oris/importer/solve/shot_solver.h"
#include "oris/importer/core/triangulate.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"
#include "procedural_setup.h"

namespace {

using namespace oris;
using namespace oris::importer;

using test::ProceduralSetup;
const ProceduralSetup& setup() { return test::procedural_setup(); }

using NamedWeights = std::vector<std::pair<std::string, double>>;

Eigen::VectorXd weights_of(const BlendshapeRig& rig, const NamedWeights& named) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.shape_count());
  for (const auto& [name, value] : named) {
    const int s = rig.find_shape(name);
    EXPECT_GE(s, 0) << name;
    if (s >= 0) w[s] = value;
  }
  return w;
}

// Shapes whose deltas move the markers independently (solve_blendshape_fit_test.cpp recovers them
// exactly from two cameras); every other shape is excluded where a unique answer is needed.
const std::vector<std::string> kObserved = {"jawOpen",     "mouthSmile_L", "mouthSmile_R", "browInnerUp",
                                            "cheekPuff",   "browDown_L",   "mouthPucker",  "noseSneer_L"};

std::vector<std::string> all_but(const BlendshapeRig& rig, const std::vector<std::string>& kept) {
  std::vector<std::string> excluded;
  for (const std::string& name : rig.shape_names)
    if (std::find(kept.begin(), kept.end(), name) == kept.end()) excluded.push_back(name);
  return excluded;
}

// The exact pixels of every marker in front of each camera named in `camera_names` (all when empty) on
// the mesh of `truth` (#S).
CaptureFrame exact_frame(const ProceduralSetup& s, const Eigen::VectorXd& truth, int number,
                         const std::vector<std::string>& camera_names = {}) {
  const Vertices mesh = s.rig.evaluate(truth);
  CaptureFrame frame;
  frame.frame = number;
  for (const Camera& camera : s.cameras) {
    if (!camera_names.empty() &&
        std::find(camera_names.begin(), camera_names.end(), camera.name) == camera_names.end())
      continue;
    auto& dots = frame.markers[camera.name];
    for (const MarkerPoint& m : s.desc.markers) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) x += m.weights[static_cast<size_t>(k)] * mesh.row(m.vertices[static_cast<size_t>(k)]).transpose();
      if (camera.projection.row(2).head<3>().dot(x) + camera.projection(2, 3) <= 0.0) continue;
      dots[m.name] = project(camera.projection, x);
    }
  }
  return frame;
}

Capture capture_of(const ProceduralSetup& s, std::vector<CaptureFrame> frames) {
  Capture c;
  c.cameras = s.cameras;
  c.first_frame = frames.empty() ? 0 : frames.front().frame;
  c.frame_count = frames.empty() ? 0 : frames.back().frame - frames.front().frame + 1;
  c.frames = std::move(frames);
  return c;
}

// Exact frames first_frame, first_frame + 1, ... of the truths.
Capture exact_capture(const ProceduralSetup& s, const std::vector<Eigen::VectorXd>& truths, int first_frame = 1) {
  std::vector<CaptureFrame> frames;
  for (size_t i = 0; i < truths.size(); ++i)
    frames.push_back(exact_frame(s, truths[i], first_frame + static_cast<int>(i)));
  return capture_of(s, std::move(frames));
}

std::vector<FrameSolve> solve_frames(ShotSolver& solver, int first, int last, int emit_from = std::numeric_limits<int>::min()) {
  std::vector<FrameSolve> out;
  ShotState state;
  solver.solve(first, last, state, [&](FrameSolve& f) { out.push_back(f); }, emit_from);
  return out;
}

double max_abs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

bool identical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

// Step 1's ridge for the known-answer tests: 1e-9 (unique minimizer, bias ~1e-9) instead of the default
// 1e-3, which trades a small bias (about 1e-3 relative) for stable weights on noisy captures.
constexpr double kExactRidge = 1e-9;

SolveOptions markers_only() {
  SolveOptions o;
  o.contours = false;
  o.ridge = kExactRidge;
  return o;
}

// Frames of the scripted performance (synth_script.h), 0-based rows, as rig weights (rows x #S).
Eigen::MatrixXd script_weights(const ProceduralSetup& s, const std::vector<int>& rows) {
  const WeightsTable script = synth::scripted_performance();
  const Eigen::MatrixXd all = rig_weights_from_table(script, map_weight_columns(script.names, s.rig), s.rig.shape_count());
  Eigen::MatrixXd w(static_cast<Eigen::Index>(rows.size()), s.rig.shape_count());
  for (size_t i = 0; i < rows.size(); ++i) w.row(static_cast<Eigen::Index>(i)) = all.row(rows[i]);
  return w;
}

// A rendered capture (markers and traced curves, default noise and dropout) of those frames, numbered
// 1001, 1002, ...
Capture synthesized(const ProceduralSetup& s, const std::vector<int>& rows) {
  const synth::SynthScene scene = synth::make_synth_scene(s.rig, s.desc, s.cameras, "procedural");
  std::vector<int> numbers;
  for (size_t i = 0; i < rows.size(); ++i) numbers.push_back(1001 + static_cast<int>(i));
  synth::SynthOptions options;
  options.threads = 2;  // same result for any count
  return synth::synthesize_capture(scene, script_weights(s, rows), numbers, 30.0, options);
}

std::vector<int> consecutive(int first, int count) {
  std::vector<int> rows;
  for (int i = 0; i < count; ++i) rows.push_back(first + i);
  return rows;
}

// 1. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, NoiseFreeInSubspaceMarkersGiveTheTruth) {
  const ProceduralSetup& s = setup();
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 0.4}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}, {"cheekPuff", 0.3}}),
      weights_of(s.rig, {{"jawOpen", 0.1}, {"mouthSmile_R", 0.8}, {"browDown_L", 0.4}, {"mouthPucker", 0.2}}),
      weights_of(s.rig, {{"jawOpen", 0.55}, {"mouthSmile_L", 0.35}, {"mouthSmile_R", 0.45}, {"browInnerUp", 0.15},
                         {"cheekPuff", 0.6}, {"browDown_L", 0.25}, {"mouthPucker", 0.5}, {"noseSneer_L", 0.3}}),
      Eigen::VectorXd::Zero(s.rig.shape_count()),
      weights_of(s.rig, {{"noseSneer_L", 0.7}, {"mouthPucker", 0.9}, {"jawOpen", 0.95}}),
      weights_of(s.rig, {{"browInnerUp", 1.0}, {"cheekPuff", 0.05}, {"mouthSmile_L", 0.25}, {"mouthSmile_R", 0.3}}),
  };
  const Capture capture = exact_capture(s, truths, 11);
  SolveOptions options = markers_only();
  options.correctives = false;
  options.exclude_shapes = all_but(s.rig, kObserved);
  ShotSolver solver(s.rig, s.desc, capture, options);
  EXPECT_EQ(solver.shapes().size(), kObserved.size());
  const std::vector<FrameSolve> frames = solve_frames(solver, 11, 16);
  ASSERT_EQ(frames.size(), truths.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].frame, 11 + static_cast<int>(i));
    EXPECT_FALSE(frames[i].carried);
    ASSERT_EQ(frames[i].weights.size(), s.rig.shape_count());
    EXPECT_LT((frames[i].weights - truths[i]).cwiseAbs().maxCoeff(), 1e-4) << "frame " << frames[i].frame;
    EXPECT_GT(frames[i].fit_residuals.markers_px.count, 150);  // both cameras see most of the markers
    EXPECT_LT(frames[i].fit_residuals.markers_px.max, 1e-3);   // pixels
    EXPECT_LT(max_abs(frames[i].mesh - s.rig.evaluate(truths[i])), 1e-3);  // rig units (cm)
  }
}

// 2. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, WeightsStayInsideTheRigDescriptionsBounds) {
  const ProceduralSetup& s = setup();
  RigDescription desc = s.desc;
  desc.shape_bounds["mouthSmile_R"] = {-0.25, 0.3};
  desc.shape_bounds["browInnerUp"] = {0.0, 0.7};
  // jawOpen 1.3, cheekPuff -0.4, browInnerUp 0.9 / 0.0 and mouthSmile_R 0.6 / -0.5 are outside the box;
  // mouthSmile_R -0.15 is inside its own (negative) bounds.
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 1.3}, {"mouthSmile_L", 0.6}, {"cheekPuff", -0.4}}),
      weights_of(s.rig, {{"jawOpen", 0.3}, {"mouthSmile_R", -0.15}, {"browInnerUp", 0.4}}),
      weights_of(s.rig, {{"mouthSmile_R", 0.6}, {"browInnerUp", 0.9}, {"mouthPucker", 1.4}}),
      weights_of(s.rig, {{"mouthSmile_R", -0.5}, {"jawOpen", -0.3}, {"noseSneer_L", 0.5}}),
  };
  const Capture capture = exact_capture(s, truths, 1);

  for (bool whole_rig : {false, true}) {
    SCOPED_TRACE(whole_rig ? "whole rig" : "observed subset");
    SolveOptions options = markers_only();
    options.correctives = false;
    if (!whole_rig) options.exclude_shapes = all_but(s.rig, kObserved);
    ShotSolver solver(s.rig, desc, capture, options);
    const std::vector<FrameSolve> frames = solve_frames(solver, 1, 4);
    ASSERT_EQ(frames.size(), 4u);
    for (const FrameSolve& f : frames)
      for (int j = 0; j < s.rig.shape_count(); ++j) {
        const auto [lo, hi] = desc.bounds_of(s.rig.shape_names[static_cast<size_t>(j)]);
        EXPECT_GE(f.weights[j], lo) << s.rig.shape_names[static_cast<size_t>(j)] << " frame " << f.frame;
        EXPECT_LE(f.weights[j], hi) << s.rig.shape_names[static_cast<size_t>(j)] << " frame " << f.frame;
      }
    if (!whole_rig) {
      // The truth's out-of-box weights end on their bound; an in-box negative weight is recovered.
      EXPECT_EQ(frames[0].weights[s.rig.find_shape("jawOpen")], 1.0);
      EXPECT_EQ(frames[0].weights[s.rig.find_shape("cheekPuff")], 0.0);
      EXPECT_LT((frames[1].weights - truths[1]).cwiseAbs().maxCoeff(), 1e-4);
      EXPECT_NEAR(frames[1].weights[s.rig.find_shape("mouthSmile_R")], -0.15, 1e-4);
      EXPECT_GT(frames[0].fit_residuals.markers_px.rms, 0.1);  // the truth is out of reach
    }
  }
}

// 3. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, ExcludedShapesAreZeroInEveryFrame) {
  const ProceduralSetup& s = setup();
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 0.4}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}}),
      weights_of(s.rig, {{"jawOpen", 0.8}, {"mouthSmile_L", 0.2}, {"cheekPuff", 0.5}}),
      weights_of(s.rig, {{"jawOpen", 0.2}, {"mouthSmile_L", 0.9}}),
  };
  const Capture capture = exact_capture(s, truths, 1);
  SolveOptions options = markers_only();
  options.correctives = false;
  options.exclude_shapes = {"jawOpen", "mouthSmile_L"};
  ShotSolver solver(s.rig, s.desc, capture, options);
  EXPECT_EQ(static_cast<int>(solver.shapes().size()), s.rig.shape_count() - 2);
  for (int shape : solver.shapes()) {
    EXPECT_NE(shape, s.rig.find_shape("jawOpen"));
    EXPECT_NE(shape, s.rig.find_shape("mouthSmile_L"));
  }
  const std::vector<FrameSolve> frames = solve_frames(solver, 1, 3);
  ASSERT_EQ(frames.size(), 3u);
  for (const FrameSolve& f : frames) {
    EXPECT_EQ(f.weights[s.rig.find_shape("jawOpen")], 0.0) << f.frame;
    EXPECT_EQ(f.weights[s.rig.find_shape("mouthSmile_L")], 0.0) << f.frame;
    EXPECT_GT(f.fit_residuals.markers_px.rms, 0.1);  // the truth needs them
  }

  options.exclude_shapes = {"jawOpen", "notAShape"};
  try {
    ShotSolver bad(s.rig, s.desc, capture, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notAShape"), std::string::npos) << e.what();
  }
}

// 4. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, ThreadCountDoesNotChangeTheResult) {
  const ProceduralSetup& s = setup();
  const Capture capture = synthesized(s, {10, 40, 70, 100, 130, 145, 175, 200});
  bool any_curve = false;
  for (const CaptureFrame& f : capture.frames) any_curve |= !f.curves.empty();
  ASSERT_TRUE(any_curve);

  std::vector<std::vector<FrameSolve>> runs;
  for (int threads : {1, 3}) {
    SolveOptions options;  // contours and correctives on
    options.threads = threads;
    ShotSolver solver(s.rig, s.desc, capture, options);
    runs.push_back(solve_frames(solver, 1001, 1008));
  }
  ASSERT_EQ(runs[0].size(), 8u);
  ASSERT_EQ(runs[1].size(), 8u);
  bool any_corrective = false, any_lip = false;
  for (size_t i = 0; i < runs[0].size(); ++i) {
    const FrameSolve &a = runs[0][i], &b = runs[1][i];
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_TRUE(identical(a.weights, b.weights)) << "frame " << a.frame;
    EXPECT_TRUE(identical(a.corrective, b.corrective)) << "frame " << a.frame;
    EXPECT_TRUE(identical(a.mesh, b.mesh)) << "frame " << a.frame;
    EXPECT_EQ(a.final_residuals.markers_px.rms, b.final_residuals.markers_px.rms);
    any_corrective |= max_abs(a.corrective) > 0.0;
    any_lip |= a.fit_residuals.lip_curves_px.count > 0;
  }
  EXPECT_TRUE(any_corrective);  // step 2 ran
  EXPECT_TRUE(any_lip);         // curves entered the solve

  // Untracked frames inside a batch: 1003 an empty entry, 1005 no entry.
  Capture gaps = capture;
  gaps.frames[2] = CaptureFrame{};
  gaps.frames[2].frame = 1003;
  gaps.frames.erase(gaps.frames.begin() + 4);
  std::vector<std::vector<FrameSolve>> gap_runs;
  for (int threads : {1, 3}) {
    SolveOptions options;
    options.threads = threads;
    ShotSolver solver(s.rig, s.desc, gaps, options);
    gap_runs.push_back(solve_frames(solver, 1001, 1008));
  }
  ASSERT_EQ(gap_runs[0].size(), 8u);
  ASSERT_EQ(gap_runs[1].size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    const FrameSolve &a = gap_runs[0][i], &b = gap_runs[1][i];
    EXPECT_EQ(a.carried, i == 2 || i == 4) << a.frame;
    EXPECT_EQ(b.carried, a.carried) << a.frame;
    EXPECT_TRUE(identical(a.weights, b.weights)) << "frame " << a.frame;
    EXPECT_TRUE(identical(a.corrective, b.corrective)) << "frame " << a.frame;
    EXPECT_TRUE(identical(a.mesh, b.mesh)) << "frame " << a.frame;
    if (a.carried) {
      EXPECT_TRUE(identical(a.mesh, gap_runs[0][i - 1].mesh)) << "frame " << a.frame;
      EXPECT_TRUE(identical(b.mesh, gap_runs[1][i - 1].mesh)) << "frame " << a.frame;
    }
  }
}

// 5. -----------------------------------------------------------------------------------------------

// Solves frames 1001..1020 whole, then frames chunk_first - 10 .. 1020 from a fresh state emitting from
// chunk_first, and compares the emitted frames.
void expect_chunk_reproduces_whole_run(const Capture& capture, const SolveOptions& options) {
  const ProceduralSetup& s = setup();
  ShotSolver solver(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> whole = solve_frames(solver, 1001, 1020);
  ASSERT_EQ(whole.size(), 20u);

  const int chunk_first = 1013, pre_roll = 10;
  const std::vector<FrameSolve> chunk = solve_frames(solver, chunk_first - pre_roll, 1020, chunk_first);
  ASSERT_EQ(chunk.size(), 8u);  // the pre-roll is not emitted
  EXPECT_EQ(chunk.front().frame, chunk_first);
  for (const FrameSolve& f : chunk) {
    const FrameSolve& w = whole[static_cast<size_t>(f.frame - 1001)];
    ASSERT_EQ(w.frame, f.frame);
    EXPECT_LT((f.weights - w.weights).cwiseAbs().maxCoeff(), 1e-6) << "frame " << f.frame;
    EXPECT_LT(max_abs(f.mesh - w.mesh), 1e-6) << "frame " << f.frame;  // rig units
  }
}

TEST(ShotSolver, ChunkWithPreRollReproducesTheWholeRun) {
  const ProceduralSetup& s = setup();
  const Capture capture = synthesized(s, consecutive(132, 20));  // frames 1001..1020, through the wide open mouth
  {
    SCOPED_TRACE("markers only, whole rig");
    expect_chunk_reproduces_whole_run(capture, markers_only());
  }
  {
    SCOPED_TRACE("lip and lid curves, mouth and brow shapes");
    SolveOptions options;
    options.exclude_shapes = all_but(s.rig, kObserved);
    expect_chunk_reproduces_whole_run(capture, options);
  }
  {
    SCOPED_TRACE("continuing from the state of the frames before: bit-identical");
    ShotSolver solver(s.rig, s.desc, capture, SolveOptions{});
    const std::vector<FrameSolve> whole = solve_frames(solver, 1001, 1020);
    std::vector<FrameSolve> parts;
    ShotState state;
    for (const auto& [first, last] : {std::pair{1001, 1007}, std::pair{1008, 1008}, std::pair{1009, 1020}})
      solver.solve(first, last, state, [&](FrameSolve& f) { parts.push_back(f); });
    ASSERT_EQ(parts.size(), whole.size());
    for (size_t i = 0; i < parts.size(); ++i) {
      EXPECT_EQ(parts[i].frame, whole[i].frame);
      EXPECT_TRUE(identical(parts[i].weights, whole[i].weights)) << "frame " << whole[i].frame;
      EXPECT_TRUE(identical(parts[i].mesh, whole[i].mesh)) << "frame " << whole[i].frame;
    }
  }
}

// With curves on and the whole rig: shapes only the lid curves see (eyeLookIn, eyeLookUp, eyeWide) are
// barely determined, so a frame that projected its contours on the previous frame's mesh kept a memory of
// it (1.3e-2 in weight after 10 frames of pre-roll). Projecting on the frame's own marker fit removes it.
TEST(ShotSolver, ChunkWithPreRollReproducesTheWholeRunWithCurvesAndTheWholeRig) {
  const ProceduralSetup& s = setup();
  expect_chunk_reproduces_whole_run(synthesized(s, consecutive(132, 20)), SolveOptions{});
}

// 6. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, UntrackedFramesCarryThePreviousResult) {
  const ProceduralSetup& s = setup();
  const Eigen::VectorXd truth2 = weights_of(s.rig, {{"jawOpen", 0.3}, {"mouthSmile_L", 0.4}});
  const Eigen::VectorXd truth3 = weights_of(s.rig, {{"jawOpen", 0.5}, {"mouthSmile_L", 0.2}, {"cheekPuff", 0.4}});
  const Eigen::VectorXd truth6 = weights_of(s.rig, {{"jawOpen", 0.2}, {"browInnerUp", 0.6}});
  // Frame 1: an empty entry (leading); 4: an empty entry; 5: no entry at all.
  CaptureFrame empty1, empty4;
  empty1.frame = 1;
  empty4.frame = 4;
  empty4.markers[s.cameras[0].name];  // a camera with no dot is nothing tracked either
  // Out of subspace (cheekPuff excluded below) so that the correctives are not zero.
  const Capture capture =
      capture_of(s, {empty1, exact_frame(s, truth2, 2), exact_frame(s, truth3, 3), empty4, exact_frame(s, truth6, 6)});
  SolveOptions options;  // contours (none traced) and correctives on
  options.ridge = kExactRidge;
  options.exclude_shapes = all_but(s.rig, {"jawOpen", "mouthSmile_L", "browInnerUp"});
  ShotSolver solver(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> frames = solve_frames(solver, 1, 6);
  ASSERT_EQ(frames.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(frames[static_cast<size_t>(i)].frame, i + 1);

  // Leading untracked frame: the neutral.
  EXPECT_TRUE(frames[0].carried);
  EXPECT_EQ(max_abs(frames[0].weights), 0.0);
  ASSERT_EQ(frames[0].weights.size(), s.rig.shape_count());
  EXPECT_EQ(max_abs(frames[0].corrective), 0.0);
  EXPECT_TRUE(identical(frames[0].mesh, s.rig.neutral));

  EXPECT_FALSE(frames[1].carried);
  EXPECT_FALSE(frames[2].carried);
  EXPECT_LT((frames[1].weights - truth2).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(max_abs(frames[2].corrective), 0.0);  // the corrective absorbs cheekPuff
  for (size_t i : {size_t{3}, size_t{4}}) {
    EXPECT_TRUE(frames[i].carried) << frames[i].frame;
    EXPECT_TRUE(identical(frames[i].weights, frames[2].weights)) << frames[i].frame;
    EXPECT_TRUE(identical(frames[i].corrective, frames[2].corrective)) << frames[i].frame;
    EXPECT_TRUE(identical(frames[i].mesh, frames[2].mesh)) << frames[i].frame;
  }
  EXPECT_FALSE(frames[5].carried);
  EXPECT_LT((frames[5].weights - truth6).cwiseAbs().maxCoeff(), 1e-4);
}

// 7. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, OneCamerasMarkersStillSolve) {
  const ProceduralSetup& s = setup();
  ASSERT_EQ(s.cameras.size(), 2u);
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 0.4}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}}),
      weights_of(s.rig, {{"jawOpen", 0.5}, {"mouthSmile_L", 0.3}, {"cheekPuff", 0.4}, {"mouthPucker", 0.3}}),
      weights_of(s.rig, {{"jawOpen", 0.2}, {"mouthSmile_R", 0.7}, {"browDown_L", 0.5}, {"noseSneer_L", 0.2}}),
  };
  const Capture capture = capture_of(s, {exact_frame(s, truths[0], 1), exact_frame(s, truths[1], 2, {s.cameras[0].name}),
                                         exact_frame(s, truths[2], 3, {s.cameras[1].name})});
  ASSERT_EQ(capture.frames[1].markers.size(), 1u);
  SolveOptions options = markers_only();
  options.correctives = false;
  options.exclude_shapes = all_but(s.rig, kObserved);
  ShotSolver solver(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> frames = solve_frames(solver, 1, 3);
  ASSERT_EQ(frames.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(frames[i].carried);
    EXPECT_LT((frames[i].weights - truths[i]).cwiseAbs().maxCoeff(), 1e-3) << "frame " << frames[i].frame;
  }
  EXPECT_LT(frames[1].fit_residuals.markers_px.count, frames[0].fit_residuals.markers_px.count);
}

// 8. -----------------------------------------------------------------------------------------------

// A two-point lip curve in front of the mouth (its pixels do not matter to the checks).
CurveTrack lip_curve(const std::string& camera, const std::string& contour) {
  CurveTrack c;
  c.camera = camera;
  c.contour = contour;
  c.span = {0.0, 1.0};
  c.points = {Eigen::Vector2d(900, 600), Eigen::Vector2d(1000, 610)};
  return c;
}

// Constructs a solver and solves every frame; the error may come from either.
void construct_and_solve(const BlendshapeRig& rig, const RigDescription& desc, const Capture& capture,
                         SolveOptions options, const std::string& file) {
  options.correctives = false;  // the checks come before step 2
  ShotSolver solver(rig, desc, capture, options, file);
  ShotState state;
  solver.solve(capture.frames.front().frame, capture.frames.back().frame, state, [](FrameSolve&) {});
}

void expect_input_error(const std::function<void()>& run, const std::vector<std::string>& mentions) {
  try {
    run();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const std::string& m : mentions) EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what();
  }
}

TEST(ShotSolver, BadInputThrowsInputError) {
  const ProceduralSetup& s = setup();
  const Eigen::VectorXd truth = weights_of(s.rig, {{"jawOpen", 0.3}});
  const std::string file = "shots/take7.capture.json";

  {  // a curve on a contour the rig description lacks: caught before any frame is solved
    RigDescription desc = s.desc;
    desc.contours.erase("lip_upper");
    Capture capture = exact_capture(s, {truth});
    capture.frames[0].curves.push_back(lip_curve(s.cameras[0].name, "lip_upper"));
    SolveOptions options;
    options.correctives = false;
    expect_input_error([&] { ShotSolver solver(s.rig, desc, capture, options, file); }, {file, "lip_upper"});
  }
  {  // a curve through a camera the capture lacks (found when its frame is solved)
    Capture capture = exact_capture(s, {truth});
    capture.frames[0].curves.push_back(lip_curve("hmc_nowhere", "lip_upper"));
    expect_input_error([&] { construct_and_solve(s.rig, s.desc, capture, SolveOptions{}, file); }, {file});
  }
  {  // markers seen by a camera the capture lacks
    Capture capture = exact_capture(s, {truth});
    capture.frames[0].markers["hmc_nowhere"] = capture.frames[0].markers[s.cameras[0].name];
    expect_input_error([&] { construct_and_solve(s.rig, s.desc, capture, markers_only(), file); }, {file, "hmc_nowhere"});
  }
  {  // a marker the rig description lacks
    Capture capture = exact_capture(s, {truth});
    capture.frames[0].markers[s.cameras[0].name]["notAMarker"] = Eigen::Vector2d(10, 10);
    expect_input_error([&] { construct_and_solve(s.rig, s.desc, capture, markers_only(), file); }, {file, "notAMarker"});
  }

  const Capture capture = exact_capture(s, {truth});
  auto bad_option = [&](const std::function<void(SolveOptions&)>& change, const std::string& option) {
    SCOPED_TRACE(option);
    SolveOptions options = markers_only();
    change(options);
    expect_input_error([&] { ShotSolver solver(s.rig, s.desc, capture, options, file); }, {option});
  };
  bad_option([](SolveOptions& o) { o.threads = 0; }, "solve options: threads");
  bad_option([](SolveOptions& o) { o.contour_iterations = 0; }, "solve options: contour_iterations");
  bad_option([](SolveOptions& o) { o.smooth = -1.0; }, "solve options: smooth");
  bad_option([](SolveOptions& o) { o.corrective.laplacian = -1.0; }, "solve options: corrective.laplacian");
  bad_option([](SolveOptions& o) { o.exclude_shapes = {"notAShape"}; }, "solve options: exclude_shapes");
  bad_option([&](SolveOptions& o) { o.holdout_markers = {s.desc.markers[0].name, "notAMarker"}; }, "notAMarker");
}

// 9. -----------------------------------------------------------------------------------------------

TEST(ShotSolver, HeldOutMarkersAreMeasuredNotUsed) {
  const ProceduralSetup& s = setup();
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 0.4}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}}),
      weights_of(s.rig, {{"jawOpen", 0.6}, {"mouthSmile_R", 0.3}, {"cheekPuff", 0.4}, {"noseSneer_L", 0.5}}),
  };
  const Capture capture = exact_capture(s, truths, 1);
  const std::vector<std::string> held = {s.desc.markers[0].name, s.desc.markers[7].name, s.desc.markers[21].name};
  std::vector<int> held_observations;  // per frame
  for (const CaptureFrame& f : capture.frames) {
    int n = 0;
    for (const auto& [camera, dots] : f.markers)
      for (const std::string& name : held) n += static_cast<int>(dots.count(name));
    held_observations.push_back(n);
  }
  ASSERT_GE(held_observations[0], 3);

  SolveOptions options = markers_only();
  options.exclude_shapes = all_but(s.rig, kObserved);
  options.correctives = false;  // the reference needs step 1 only
  ShotSolver all_markers(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> reference = solve_frames(all_markers, 1, 2);
  options.correctives = true;
  options.holdout_markers = held;
  ShotSolver holding_out(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> frames = solve_frames(holding_out, 1, 2);
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_EQ(reference.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(reference[i].fit_residuals.holdout_px.count, 0);
    EXPECT_EQ(frames[i].fit_residuals.markers_px.count,
              reference[i].fit_residuals.markers_px.count - held_observations[i]);
    EXPECT_EQ(frames[i].final_residuals.markers_px.count, frames[i].fit_residuals.markers_px.count);
    EXPECT_EQ(frames[i].fit_residuals.holdout_px.count, held_observations[i]);
    EXPECT_EQ(frames[i].final_residuals.holdout_px.count, held_observations[i]);
    EXPECT_LT(frames[i].fit_residuals.holdout_px.max, 0.01);    // pixels
    EXPECT_LT(frames[i].final_residuals.holdout_px.max, 0.01);  // pixels
    EXPECT_LT((frames[i].weights - truths[i]).cwiseAbs().maxCoeff(), 1e-4);
  }

  // Moving the held-out dots changes nothing but their measured residual.
  Capture moved = capture;
  for (CaptureFrame& f : moved.frames)
    for (auto& [camera, dots] : f.markers)
      for (const std::string& name : held)
        if (dots.count(name)) dots[name] += Eigen::Vector2d(30.0, -40.0);
  ShotSolver moved_solver(s.rig, s.desc, moved, options);
  const std::vector<FrameSolve> moved_frames = solve_frames(moved_solver, 1, 2);
  ASSERT_EQ(moved_frames.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(identical(moved_frames[i].weights, frames[i].weights));
    EXPECT_TRUE(identical(moved_frames[i].mesh, frames[i].mesh));
    EXPECT_NEAR(moved_frames[i].final_residuals.holdout_px.rms, 50.0, 0.1);  // |(30, -40)| pixels
  }
}

// 10. ----------------------------------------------------------------------------------------------

TEST(ShotSolver, CorrectivesReduceTheResidualsOfAnOutOfSubspaceCapture) {
  const ProceduralSetup& s = setup();
  const std::vector<Eigen::VectorXd> truths = {
      weights_of(s.rig, {{"jawOpen", 0.3}, {"mouthSmile_L", 0.7}, {"mouthFunnel", 0.4}, {"browInnerUp", 0.3}}),
      weights_of(s.rig, {{"jawOpen", 0.2}, {"mouthSmile_R", 0.6}, {"mouthPucker", 0.5}, {"mouthFunnel", 0.2}}),
      weights_of(s.rig, {{"jawOpen", 0.5}, {"mouthSmile_L", 0.4}, {"mouthSmile_R", 0.4}}),
  };
  const Capture capture = exact_capture(s, truths, 1);
  SolveOptions options = markers_only();
  options.exclude_shapes = {"mouthSmile_L", "mouthSmile_R", "mouthFunnel"};
  {
    ShotSolver solver(s.rig, s.desc, capture, options);
    const std::vector<FrameSolve> frames = solve_frames(solver, 1, 3);
    ASSERT_EQ(frames.size(), 3u);
    for (const FrameSolve& f : frames) {
      EXPECT_GT(f.fit_residuals.markers_px.rms, 0.1) << f.frame;  // out of the subspace
      EXPECT_LT(f.final_residuals.markers_px.rms, f.fit_residuals.markers_px.rms) << f.frame;
      EXPECT_EQ(f.final_residuals.markers_px.count, f.fit_residuals.markers_px.count);
      EXPECT_EQ(f.corrective.rows(), static_cast<Eigen::Index>(solver.corrective_vertices().size()));
      EXPECT_GT(max_abs(f.corrective), 0.0);
      // mesh = V_blend + dV, dV on the corrective vertices only
      Vertices expected = s.rig.evaluate(f.weights);
      for (size_t k = 0; k < solver.corrective_vertices().size(); ++k)
        expected.row(solver.corrective_vertices()[k]) += f.corrective.row(static_cast<Eigen::Index>(k));
      EXPECT_LT(max_abs(f.mesh - expected), 1e-12);
    }
  }
  options.correctives = false;
  {
    ShotSolver solver(s.rig, s.desc, capture, options);
    const std::vector<FrameSolve> frames = solve_frames(solver, 1, 3);
    ASSERT_EQ(frames.size(), 3u);
    for (const FrameSolve& f : frames) {
      EXPECT_EQ(f.corrective.rows(), static_cast<Eigen::Index>(solver.corrective_vertices().size()));
      EXPECT_EQ(f.corrective.cols(), 3);
      EXPECT_EQ(max_abs(f.corrective), 0.0);
      EXPECT_TRUE(identical(f.mesh, s.rig.evaluate(f.weights))) << f.frame;
      EXPECT_EQ(f.final_residuals.markers_px.rms, f.fit_residuals.markers_px.rms);
    }
  }
}

// 11. ----------------------------------------------------------------------------------------------

TEST(ShotSolver, FixedContoursKeepTheFirstFramesCandidates) {
  const ProceduralSetup& s = setup();
  const Capture capture = synthesized(s, {0, 60, 145, 175, 220});
  SolveOptions options;
  options.correctives = false;
  options.fixed_contours = true;
  ShotSolver solver(s.rig, s.desc, capture, options);
  const std::vector<FrameSolve> frames = solve_frames(solver, 1001, 1005);
  ASSERT_EQ(frames.size(), 5u);
  std::map<std::pair<std::string, int>, int> first;
  for (const ContourChoiceReport& r : frames[0].contour_choices) {
    EXPECT_FALSE(r.fixed);
    first[{r.contour, r.camera}] = r.candidate;
  }
  ASSERT_FALSE(first.empty());
  for (size_t i = 1; i < frames.size(); ++i) {
    EXPECT_FALSE(frames[i].contour_choices.empty()) << frames[i].frame;
    for (const ContourChoiceReport& r : frames[i].contour_choices) {
      SCOPED_TRACE(r.contour + " camera " + std::to_string(r.camera) + " frame " + std::to_string(frames[i].frame));
      const auto it = first.find({r.contour, r.camera});
      ASSERT_NE(it, first.end()) << "not traced on the first frame";
      EXPECT_TRUE(r.fixed);
      EXPECT_EQ(r.candidate, it->second);
    }
  }

  // Without --fixed-contours some later frame chooses another candidate (the open mouth, the pressed
  // lips), so the check above is not vacuous.
  options.fixed_contours = false;
  ShotSolver free_solver(s.rig, s.desc, capture, options);
  int changed = 0;
  for (const FrameSolve& f : solve_frames(free_solver, 1001, 1005))
    for (const ContourChoiceReport& r : f.contour_choices) {
      EXPECT_FALSE(r.fixed);
      const auto it = first.find({r.contour, r.camera});
      changed += it != first.end() && it->second != r.candidate;
    }
  EXPECT_GT(changed, 0);
}

}  // namespace
