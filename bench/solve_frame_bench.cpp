// The whole per-frame solve of `oris solve` (shot_solver.h) with its defaults on one thread: contour
// correspondence, step 1 (eq. 3), the lids cast onto the cornea and step 2 (eq. 4, the Woodbury fast path).
// Each iteration solves the next frame of a synthesized capture, continuing the shot's state (the capture
// cycles); ShotSolver's construction is outside the timing and reported once as setup_ms. Counters per
// frame (averages): constraints_ms, fit_ms, corrective_ms, measure_ms (FrameSolve::times), fit_iterations,
// the constraint counts and step2_rows (2 per marker and lip point, 3 per bundle and lid point).
//   BM_Solve_Frame/procedural: the procedural face, 24 frames: every 10th frame of the scripted performance
//     (blinks, smiles, speech, wide open, pressed lips, lip rolls), renumbered 1..24.
//   BM_Solve_Frame/ict: ICT-FaceKit (ORIS_ICT_RIG=<build>/data/ict/ict.rig.json, made by `ctest -R data.ict`),
//     12 frames: every 10th frame of the facecap take (ORIS_DATA_DIR, default /work/shared/data,
//     facecap/derived/facecap_weights_frames.csv) from frame 0. Skipped without either file.
//   BM_Solve_Frame_QR/...: the same frames with step 2 by CorrectiveSolver::solve_qr (the paper's per-frame
//     SparseQR) instead: ShotSolver runs without correctives (contours, step 1, measure) and the step-2
//     constraints are rebuilt as ShotSolver::solve_step2 builds them (that rebuild is not timed). SparseQR of
//     the whole face takes minutes per frame, so the QR baseline moves only the rig's "mouth" region (its
//     border held), as BM_Solve_Corrective_QR/mouth does; corrective_ms is that SparseQR alone, and it runs one
//     iteration (the first frame; its time is in docs/benchmarks.md). Untimed, the same frame's
//     fast path on the same region gives woodbury_mouth_ms and qr_vs_woodbury_max (largest |dV| difference,
//     rig units: both reach the same minimizer).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <utility>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/solve/corrective_solver.h"
#include "oris/importer/solve/eyelid_cornea.h"
#include "oris/importer/solve/point_constraints.h"
#include "oris/importer/solve/shot_solver.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"

namespace {

using namespace oris;
using namespace oris::importer;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Shot {
  BlendshapeRig rig;
  RigDescription desc;
  Capture capture;
};

// Renders `weights` rows first_row, first_row + stride, ... (count of them) as capture frames 1..count.
Shot* make_shot(BlendshapeRig rig, RigDescription desc, const Eigen::MatrixXd& weights, int first_row, int stride,
                int count, const std::string& file) {
  auto* shot = new Shot{std::move(rig), std::move(desc), {}};
  Eigen::MatrixXd picked(count, weights.cols());
  std::vector<int> numbers;
  for (int i = 0; i < count; ++i) {
    picked.row(i) = weights.row((first_row + i * stride) % weights.rows());
    numbers.push_back(i + 1);
  }
  const synth::SynthScene scene = synth::make_synth_scene(shot->rig, shot->desc, {}, file);
  shot->capture = synth::synthesize_capture(scene, picked, numbers, 30.0, synth::SynthOptions{});
  return shot;
}

const Shot* procedural_shot() {
  static const Shot* shot = [] {
    BlendshapeRig rig = make_procedural_face();
    RigDescription desc = annotate_procedural(rig);
    const WeightsTable script = synth::scripted_performance();
    const Eigen::MatrixXd w = rig_weights_from_table(script, map_weight_columns(script.names, rig), rig.shape_count());
    return make_shot(std::move(rig), std::move(desc), w, 0, 10, 24, "procedural");
  }();
  return shot;
}

// nullptr without ORIS_ICT_RIG or the facecap weights.
const Shot* ict_shot() {
  static const Shot* shot = []() -> const Shot* {
    const char* rig_path = std::getenv("ORIS_ICT_RIG");
    const char* data = std::getenv("ORIS_DATA_DIR");
    const std::filesystem::path weights_path =
        std::filesystem::path(data ? data : "/work/shared/data") / "facecap/derived/facecap_weights_frames.csv";
    if (!rig_path || !std::filesystem::exists(rig_path) || !std::filesystem::exists(weights_path)) return nullptr;
    LoadedRig loaded = load_rig(rig_path);
    const WeightsTable table = read_weights_csv(weights_path.string());
    const Eigen::MatrixXd w =
        rig_weights_from_table(table, map_weight_columns(table.names, loaded.rig), loaded.rig.shape_count());
    return make_shot(std::move(loaded.rig), std::move(loaded.description), w, 0, 10, 12, rig_path);
  }();
  return shot;
}

const char* const kIctMissing =
    "set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/) and keep "
    "facecap/derived/facecap_weights_frames.csv under ORIS_DATA_DIR";

// Per-frame sums, reported as averages.
struct FrameTotals {
  double frames = 0, constraints_ms = 0, fit_ms = 0, corrective_ms = 0, measure_ms = 0, fit_iterations = 0;
  double markers = 0, bundles = 0, lip_points = 0, lid_points = 0;

  void add(const FrameSolve& r) {
    frames += 1;
    constraints_ms += r.times.constraints_ms;
    fit_ms += r.times.fit_ms;
    corrective_ms += r.times.corrective_ms;
    measure_ms += r.times.measure_ms;
    fit_iterations += r.fit_iterations;
    markers += r.fit_residuals.markers_px.count;
    bundles += r.fit_residuals.bundles_mm.count;
    lip_points += r.fit_residuals.lip_curves_px.count;
  }

  void report(benchmark::State& state, double setup_ms) const {
    const double n = frames > 0 ? frames : 1;
    state.counters["setup_ms"] = setup_ms;
    state.counters["constraints_ms"] = constraints_ms / n;
    state.counters["fit_ms"] = fit_ms / n;
    state.counters["corrective_ms"] = corrective_ms / n;
    state.counters["measure_ms"] = measure_ms / n;
    state.counters["fit_iterations"] = fit_iterations / n;
    state.counters["markers"] = markers / n;
    state.counters["bundles"] = bundles / n;
    state.counters["lip_points"] = lip_points / n;
    state.counters["lid_points"] = lid_points / n;
    state.counters["step2_rows"] = (2 * markers + 3 * bundles + 2 * lip_points + 3 * lid_points) / n;
  }
};

void solve_frames(benchmark::State& state, const Shot* shot) {
  if (!shot) {
    state.SkipWithError(kIctMissing);
    return;
  }
  const Clock::time_point start = Clock::now();
  ShotSolver solver(shot->rig, shot->desc, shot->capture, SolveOptions{});
  const double setup_ms = ms_since(start);
  ShotState shot_state;
  FrameTotals totals;
  size_t next = 0;
  for (auto _ : state) {
    const int f = shot->capture.frames[next++ % shot->capture.frames.size()].frame;
    solver.solve(f, f, shot_state, [&](FrameSolve& r) {
      totals.add(r);
      totals.lid_points += r.fit_residuals.lids_3d_mm.count;
      benchmark::DoNotOptimize(r.mesh.data());
    });
  }
  totals.report(state, setup_ms);
}

void BM_Solve_Frame_Procedural(benchmark::State& state) { solve_frames(state, procedural_shot()); }
BENCHMARK(BM_Solve_Frame_Procedural)->Name("BM_Solve_Frame/procedural")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Solve_Frame_Ict(benchmark::State& state) { solve_frames(state, ict_shot()); }
BENCHMARK(BM_Solve_Frame_Ict)->Name("BM_Solve_Frame/ict")->Unit(benchmark::kMillisecond)->UseRealTime();

// The rig's "mouth" region and the mouth vertices with a neighbour outside it (held at dV = 0).
std::pair<std::vector<int>, std::vector<int>> mouth_region(const Shot& shot) {
  const std::vector<int>& mouth = shot.desc.regions.at("mouth");
  std::vector<char> inside(static_cast<size_t>(shot.rig.vertex_count()), 0);
  for (int v : mouth) inside[static_cast<size_t>(v)] = 1;
  std::set<int> border;
  for (Eigen::Index t = 0; t < shot.rig.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = shot.rig.triangles(t, k), b = shot.rig.triangles(t, (k + 1) % 3);
      if (inside[static_cast<size_t>(a)] && !inside[static_cast<size_t>(b)]) border.insert(a);
      if (inside[static_cast<size_t>(b)] && !inside[static_cast<size_t>(a)]) border.insert(b);
    }
  return {mouth, std::vector<int>(border.begin(), border.end())};
}

std::vector<PointConstraint> with_omega(std::vector<PointConstraint> constraints, double omega) {
  for (PointConstraint& c : constraints) c.omega = omega;
  return constraints;
}

// Step 1 by ShotSolver (no correctives), step 2 by SparseQR on the mouth region.
void solve_frames_qr(benchmark::State& state, const Shot* shot) {
  if (!shot) {
    state.SkipWithError(kIctMissing);
    return;
  }
  if (!shot->desc.regions.count("mouth")) {
    state.SkipWithError("the rig description has no \"mouth\" region");
    return;
  }
  const Clock::time_point start = Clock::now();
  SolveOptions options;
  options.correctives = false;
  ShotSolver solver(shot->rig, shot->desc, shot->capture, options);
  const auto [mouth, border] = mouth_region(*shot);
  const CorrectiveSolver qr(shot->rig.neutral, shot->rig.triangles, mouth, border, options.corrective.laplacian);
  const double setup_ms = ms_since(start);
  // The fast path on the same region and constraints (untimed), for comparison and as a check.
  const CorrectiveSolver woodbury(shot->rig.neutral, shot->rig.triangles, mouth, border, options.corrective.laplacian,
                                  constrainable_vertices(shot->desc));
  double woodbury_ms = 0.0, largest_difference = 0.0;
  const ContourSetup contours = make_contour_setup(shot->rig.neutral, shot->rig.triangles, shot->desc);
  const CorrectiveWeights& w = options.corrective;

  ShotState shot_state;
  FrameTotals totals;
  size_t next = 0;
  for (auto _ : state) {
    const CaptureFrame& frame = shot->capture.frames[next++ % shot->capture.frames.size()];
    state.PauseTiming();
    const Vertices previous_blend = shot_state.started ? shot_state.blend : shot->rig.neutral;
    const ContourChoices previous_choices = shot_state.started ? shot_state.choices : ContourChoices{};
    state.ResumeTiming();

    FrameSolve result;
    solver.solve(frame.frame, frame.frame, shot_state, [&](FrameSolve& r) { result = std::move(r); });

    // The step-2 constraints of ShotSolver::solve_step2 (omega 1, then the step-2 weights).
    state.PauseTiming();
    const Vertices blend = shot->rig.evaluate(result.weights);
    std::vector<PointConstraint> step2;
    for (PointConstraint& c : frame_point_constraints(shot->capture, frame, shot->desc, w.markers, w.bundles, "capture"))
      step2.push_back(c);
    ContourOptions contour_options;
    contour_options.weight = 1.0;
    const ContourCorrespondence correspondence =
        contour_correspondence(contours, shot->capture.cameras, frame, previous_blend, previous_choices, contour_options);
    std::vector<ContourPointConstraint> lips;
    for (const ContourPointConstraint& p : correspondence.points)
      if (p.contour.rfind("lid_", 0) != 0) lips.push_back(p);
    for (const PointConstraint& c : with_omega(as_point_constraints(lips, shot->capture.cameras), w.curves))
      step2.push_back(c);
    EyelidOptions lid_options;
    lid_options.weight = w.lids;
    const std::vector<PointConstraint> lids = as_point_constraints(eyelid_cornea_constraints(
        contours, shot->desc, shot->capture.cameras, frame, blend, correspondence.choices, lid_options));
    step2.insert(step2.end(), lids.begin(), lids.end());
    set_inverse_depths(step2, blend);
    state.ResumeTiming();

    const Clock::time_point stage = Clock::now();
    const Vertices dv = qr.solve_qr(blend, step2);
    result.times.corrective_ms = ms_since(stage);
    benchmark::DoNotOptimize(dv.data());
    state.PauseTiming();
    const Clock::time_point fast = Clock::now();
    const Vertices dv_fast = woodbury.solve(blend, step2);
    woodbury_ms += ms_since(fast);
    largest_difference = std::max(largest_difference, (dv_fast - dv).cwiseAbs().maxCoeff());
    state.ResumeTiming();
    totals.add(result);
    totals.lid_points += static_cast<double>(lids.size());
  }
  totals.report(state, setup_ms);
  state.counters["qr_free_vertices"] = qr.free_count();
  state.counters["woodbury_mouth_ms"] = woodbury_ms / std::max(1.0, totals.frames);
  state.counters["qr_vs_woodbury_max"] = largest_difference;  // rig units, the largest |dV| difference
}

void BM_Solve_Frame_QR_Procedural(benchmark::State& state) { solve_frames_qr(state, procedural_shot()); }
BENCHMARK(BM_Solve_Frame_QR_Procedural)->Name("BM_Solve_Frame_QR/procedural")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_Solve_Frame_QR_Ict(benchmark::State& state) { solve_frames_qr(state, ict_shot()); }
BENCHMARK(BM_Solve_Frame_QR_Ict)->Name("BM_Solve_Frame_QR/ict")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
