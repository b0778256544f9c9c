// The creature rig by deformation transfer (deformation_transfer.h): factor the creature's system once,
// then back-substitute every actor blendshape, onto the wide-mouth creature (creature_sculpt.h).
//   BM_Retarget_Rig/procedural: the procedural face (about 7,800 vertices, 60 shapes).
//   BM_Retarget_Rig/ict: ICT-FaceKit (26,719 vertices, 53 shapes), with
//     ORIS_ICT_RIG=<build>/data/ict/ict.rig.json (made by `ctest -R data.ict`), skipped without it.
// The time is one whole rig (factorization + all shapes); counters: factor_ms, ms_per_shape (the
// back-substitutions and right-hand sides alone), shapes.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <memory>

#include "oris/importer/creature_sculpt.h"
#include "oris/importer/deformation_transfer.h"
#include "oris/importer/procedural_face.h"
#include "oris/importer/rig_description_io.h"

namespace {

struct Case {
  oris::BlendshapeRig actor;
  oris::RigDescription desc;
  oris::Vertices creature;
};

std::unique_ptr<Case> make_case(oris::BlendshapeRig rig, oris::RigDescription desc) {
  auto c = std::make_unique<Case>();
  c->actor = std::move(rig);
  c->desc = std::move(desc);
  c->creature = oris::sculpt_wide_mouth(c->actor.neutral, c->desc, "bench").neutral;
  return c;
}

void run_case(benchmark::State& state, const Case& c) {
  using clock = std::chrono::steady_clock;
  double factor_s = 0.0, shapes_s = 0.0;
  for (auto _ : state) {
    const auto start = clock::now();
    const oris::DeformationTransfer transfer(c.actor.neutral, c.creature, c.actor.triangles, c.desc.fixed_vertices);
    const auto factored = clock::now();
    for (const oris::Vertices& delta : c.actor.deltas) {
      oris::Vertices shape = transfer.transfer_delta(delta);
      benchmark::DoNotOptimize(shape.data());
    }
    const auto done = clock::now();
    factor_s += std::chrono::duration<double>(factored - start).count();
    shapes_s += std::chrono::duration<double>(done - factored).count();
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["factor_ms"] = 1e3 * factor_s / iterations;
  state.counters["ms_per_shape"] = 1e3 * shapes_s / iterations / static_cast<double>(c.actor.shape_count());
  state.counters["shapes"] = c.actor.shape_count();
}

void BM_Retarget_Rig_procedural(benchmark::State& state) {
  static const std::unique_ptr<Case> c = [] {
    oris::BlendshapeRig rig = oris::make_procedural_face();
    oris::RigDescription desc = oris::annotate_procedural(rig);
    return make_case(std::move(rig), std::move(desc));
  }();
  run_case(state, *c);
}
BENCHMARK(BM_Retarget_Rig_procedural)->Name("BM_Retarget_Rig/procedural")->Unit(benchmark::kMillisecond);

void BM_Retarget_Rig_ict(benchmark::State& state) {
  static const std::unique_ptr<Case> c = []() -> std::unique_ptr<Case> {
    const char* path = std::getenv("ORIS_ICT_RIG");
    if (!path || !*path) return nullptr;
    oris::LoadedRig loaded = oris::load_rig(path);
    return make_case(std::move(loaded.rig), std::move(loaded.description));
  }();
  if (!c) {
    state.SkipWithError("set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/)");
    return;
  }
  run_case(state, *c);
}
BENCHMARK(BM_Retarget_Rig_ict)->Name("BM_Retarget_Rig/ict")->Unit(benchmark::kMillisecond);

}  // namespace
