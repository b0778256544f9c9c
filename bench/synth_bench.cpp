// Synthetic captures (oris_synth): one frame of `oris synth` through the two default helmet cameras:
// the full-size depth render for the markers' occlusion test, the 4x-supersampled label renders of the
// mouth and the eye, tracing, noise and triangulation.
//   BM_Synth_Frame/procedural: the procedural face (about 7,800 vertices).
// The whole-shot figure (ICT-FaceKit x facecap, 335 frames, target under 60 s) is measured with the
// command itself: scripts/make-bench-cases.sh prints it.
#include <benchmark/benchmark.h>

#include "oris/importer/rig/procedural_face.h"
#include "oris/synth/synth_script.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/synth/synthesize.h"

namespace {

using namespace oris;
using namespace oris::importer;

void BM_Synth_Frame(benchmark::State& state) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const synth::SynthScene scene = synth::make_synth_scene(rig, desc, {}, "procedural");
  const WeightsTable script = synth::scripted_performance();
  const Eigen::MatrixXd w = rig_weights_from_table(script, map_weight_columns(script.names, rig), rig.shape_count());
  synth::SynthRenderers gl;
  int i = 0;
  for (auto _ : state) {
    const Vertices V = rig.evaluate(w.row(i % w.rows()).transpose());
    benchmark::DoNotOptimize(synth::synthesize_frame(scene, V, i, i, synth::SynthOptions{}, gl));
    i += 7;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Synth_Frame)->Name("BM_Synth_Frame/procedural")->Unit(benchmark::kMillisecond);

}  // namespace
