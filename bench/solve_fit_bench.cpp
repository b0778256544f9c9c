// Step 1 of the solve for one frame: assembling A w = b from the frame's point constraints (gathered
// shapes) and the exact bounded least squares, warm-started from the previous frame.
//   BM_Solve_Fit/procedural: 100 markers x 2 cameras + 60 bundles, 60 shapes, 8k vertices.
//   BM_Solve_Fit/ict: the same constraint counts on ICT-FaceKit (53 shapes, 26.7k vertices); needs
//     ORIS_ICT_RIG=<build>/data/ict/ict.rig.json (made by `ctest -R data.ict`), skipped without it.
// Each iteration alternates between two frames, warm-started from the other's solution.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/blendshape_fit.h"
#include "oris/importer/core/triangulate.h"
#include "oris/synth/helmet_cameras.h"

namespace {

using namespace oris;
using namespace oris::importer;

// Exact pixels of up to 100 markers in both cameras (those in front of them) and 60 bundles on the
// mesh of `weights`.
std::vector<PointConstraint> frame_constraints(const BlendshapeRig& rig, const RigDescription& desc,
                                               const std::vector<Camera>& cameras, const Eigen::VectorXd& weights) {
  const Vertices mesh = rig.evaluate(weights);
  std::vector<PointConstraint> constraints;
  const size_t markers = std::min<size_t>(100, desc.markers.size());
  for (const Camera& camera : cameras)
    for (size_t i = 0; i < markers; ++i) {
      const MarkerPoint& m = desc.markers[i];
      PointConstraint c = pixel_constraint(m.vertices, m.weights, Eigen::Vector2d::Zero(), camera.projection);
      const Eigen::Vector3d x = skin_point(mesh, c);
      if (camera.projection.row(2).head<3>().dot(x) + camera.projection(2, 3) <= 0.0) continue;
      c.pixel = project(camera.projection, x);
      constraints.push_back(c);
    }
  for (size_t i = 0; i < std::min<size_t>(60, desc.markers.size()); ++i) {
    const MarkerPoint& m = desc.markers[i];
    PointConstraint c = point_constraint(m.vertices, m.weights, Eigen::Vector3d::Zero());
    c.point = skin_point(mesh, c);
    constraints.push_back(c);
  }
  return constraints;
}

void run_fit(benchmark::State& state, const BlendshapeRig& rig, const RigDescription& desc) {
  const std::vector<Camera> cameras = synth::default_helmet_cameras(rig, desc);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(rig.shape_count()), b = a;
  for (int s = 0; s < rig.shape_count(); ++s) {  // two nearby expressions, some weights at the bounds
    const auto [lo, hi] = desc.bounds_of(rig.shape_names[static_cast<size_t>(s)]);
    a[s] = std::clamp(0.3 + 0.4 * std::sin(1.7 * s), lo, hi);
    b[s] = std::clamp(0.3 + 0.4 * std::sin(1.7 * s + 0.2), lo, hi);
  }
  const std::vector<std::vector<PointConstraint>> frames = {frame_constraints(rig, desc, cameras, a),
                                                            frame_constraints(rig, desc, cameras, b)};
  const BlendshapeFit fit(rig, desc, shape_subset(rig, {}), constrainable_vertices(desc));
  BlendshapeFitResult previous = fit.fit(frames[1], {}, {}, {});
  size_t frame = 0;
  double iterations = 0;
  for (auto _ : state) {
    previous = fit.fit(frames[frame], previous.weights, previous.active, {});
    iterations += previous.iterations;
    frame ^= 1;
    benchmark::DoNotOptimize(previous.weights.data());
  }
  state.counters["constraints"] = static_cast<double>(frames[0].size());
  state.counters["rows"] = static_cast<double>(row_count(frames[0]));
  state.counters["shapes"] = static_cast<double>(rig.shape_count());
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}

void BM_Solve_Fit_Procedural(benchmark::State& state) {
  static const BlendshapeRig rig = make_procedural_face();
  static const RigDescription desc = annotate_procedural(rig);
  run_fit(state, rig, desc);
}
BENCHMARK(BM_Solve_Fit_Procedural)->Name("BM_Solve_Fit/procedural")->Unit(benchmark::kMillisecond);

void BM_Solve_Fit_Ict(benchmark::State& state) {
  const char* path = std::getenv("ORIS_ICT_RIG");
  if (!path) {
    state.SkipWithError("set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/)");
    return;
  }
  static const LoadedRig loaded = load_rig(path);
  run_fit(state, loaded.rig, loaded.description);
}
BENCHMARK(BM_Solve_Fit_Ict)->Name("BM_Solve_Fit/ict")->Unit(benchmark::kMillisecond);

}  // namespace
