// Contour constraints (paper 4.2) for one frame of the procedural face seen by the two default helmet
// cameras, 2 x (2 lip halves + 2 lids) = 8 traced curves (noise-free, from oris synth):
//   BM_Solve_Contours/procedural: silhouette counts of every candidate, the choice, the 2D
//   correspondence of all 8 curves and the 3D lid targets on the cornea. The shot's setup
//   (make_contour_setup: topology, candidate parameters) is outside the timed loop.
#include <benchmark/benchmark.h>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/solve/eyelid_cornea.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/synthesize.h"

namespace {

using namespace oris;
using namespace oris::importer;

void BM_Solve_Contours(benchmark::State& state) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const std::vector<Camera> cameras = synth::default_helmet_cameras(rig, desc);
  const synth::SynthScene scene = synth::make_synth_scene(rig, desc, cameras, "procedural");
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.shape_count());
  w[rig.find_shape("jawOpen")] = 0.3;
  w[rig.find_shape("mouthRollUpper")] = 0.6;
  const Vertices V = rig.evaluate(w);
  synth::SynthOptions options;
  options.noise_px = 0.0;
  options.dropout = 0.0;
  synth::SynthRenderers gl;
  const CaptureFrame frame = synth::synthesize_frame(scene, V, 0, 0, options, gl);
  const ContourSetup setup = make_contour_setup(rig.neutral, rig.triangles, desc);
  ContourChoices previous;
  size_t constraints = 0;
  for (auto _ : state) {
    const ContourCorrespondence c = contour_correspondence(setup, cameras, frame, V, previous);
    const std::vector<LidPointConstraint> lids = eyelid_cornea_constraints(setup, desc, cameras, frame, V, c.choices);
    constraints = c.points.size() + lids.size();
    benchmark::DoNotOptimize(constraints);
  }
  state.counters["curves"] = static_cast<double>(frame.curves.size());
  state.counters["constraints"] = static_cast<double>(constraints);
}
BENCHMARK(BM_Solve_Contours)->Name("BM_Solve_Contours/procedural")->Unit(benchmark::kMillisecond);

}  // namespace
