// Building the procedural face rig (make_procedural_face): topology, neutral and 60 dense blendshapes.
//   BM_Rig_Build/procedural: one whole build, ~8k vertices x 60 shapes.
#include <benchmark/benchmark.h>

#include "oris/importer/rig/procedural_face.h"

using namespace oris::importer;

namespace {

void BM_Rig_Build(benchmark::State& state) {
  for (auto _ : state) {
    oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
    benchmark::DoNotOptimize(rig.deltas.data());
  }
  state.counters["vertices"] = static_cast<double>(oris::importer::make_procedural_face().vertex_count());
}
BENCHMARK(BM_Rig_Build)->Name("BM_Rig_Build/procedural")->Unit(benchmark::kMillisecond);

}  // namespace
