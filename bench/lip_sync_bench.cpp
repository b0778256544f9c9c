// The lip-sync deformer (lip_sync_deformer.h) onto the wide-mouth creature (creature_sculpt.h):
//   BM_LipSync_Setup/<rig>: constructing the deformer (the mouth region's cotangent Laplacian factored,
//     the block of its inverse the lip vertices need cached), once per creature;
//   BM_LipSync_Frame/<rig>: one frame's deform() (constraints, Woodbury solve, back-substitution) on a
//     talking pose (jawOpen 0.5, mouthFunnel 0.3).
// <rig>: procedural (the procedural face), ict (ICT-FaceKit with ORIS_ICT_RIG=<build>/data/ict/ict.rig.json,
// made by `ctest -R data.ict`; skipped without it). The creature's pose is the actor's pose carried by the
// transferred shapes of the few shapes the pose uses (the deformer's cost does not depend on it).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/retarget/lip_sync_deformer.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"

using namespace oris::importer;

namespace {

struct LipCase {
  oris::importer::BlendshapeRig actor;
  oris::importer::RigDescription desc;
  oris::importer::Vertices creature_neutral, actor_pose, creature_pose;
};

std::unique_ptr<LipCase> make_lip_case(oris::importer::BlendshapeRig rig, oris::importer::RigDescription desc) {
  auto c = std::make_unique<LipCase>();
  c->actor = std::move(rig);
  c->desc = std::move(desc);
  c->creature_neutral = oris::importer::sculpt_wide_mouth(c->actor.neutral, c->desc, "bench").neutral;
  const oris::importer::DeformationTransfer transfer(c->actor.neutral, c->creature_neutral, c->actor.triangles,
                                           c->desc.fixed_vertices);
  c->actor_pose = c->actor.neutral;
  c->creature_pose = c->creature_neutral;
  for (const auto& [name, weight] : {std::pair{"jawOpen", 0.5}, std::pair{"mouthFunnel", 0.3}}) {
    const int s = c->actor.find_shape(name);
    if (s < 0) continue;
    const oris::importer::Vertices& delta = c->actor.deltas[static_cast<size_t>(s)];
    c->actor_pose += weight * delta;
    c->creature_pose += weight * transfer.transfer_delta(delta);
  }
  return c;
}

const LipCase* lip_case(const std::string& rig) {
  static std::unique_ptr<LipCase> procedural, ict;
  if (rig == "procedural") {
    if (!procedural) {
      oris::importer::BlendshapeRig r = oris::importer::make_procedural_face();
      oris::importer::RigDescription d = oris::importer::annotate_procedural(r);
      procedural = make_lip_case(std::move(r), std::move(d));
    }
    return procedural.get();
  }
  const char* path = std::getenv("ORIS_ICT_RIG");
  if (!path || !*path) return nullptr;
  if (!ict) {
    oris::importer::LoadedRig loaded = oris::importer::load_rig(path);
    ict = make_lip_case(std::move(loaded.rig), std::move(loaded.description));
  }
  return ict.get();
}

void BM_LipSync_Setup(benchmark::State& state, const std::string& rig) {
  const LipCase* c = lip_case(rig);
  if (!c) {
    state.SkipWithError("set ORIS_ICT_RIG=<build>/data/ict/ict.rig.json");
    return;
  }
  for (auto _ : state) {
    const oris::importer::LipSyncDeformer deformer(c->actor.neutral, c->creature_neutral, c->actor.triangles, c->desc, {});
    benchmark::DoNotOptimize(&deformer);
  }
}

void BM_LipSync_Frame(benchmark::State& state, const std::string& rig) {
  const LipCase* c = lip_case(rig);
  if (!c) {
    state.SkipWithError("set ORIS_ICT_RIG=<build>/data/ict/ict.rig.json");
    return;
  }
  const oris::importer::LipSyncDeformer deformer(c->actor.neutral, c->creature_neutral, c->actor.triangles, c->desc, {});
  for (auto _ : state) {
    oris::importer::Vertices dv = deformer.deform(c->actor_pose, c->creature_pose, 0);
    benchmark::DoNotOptimize(dv.data());
  }
}

BENCHMARK_CAPTURE(BM_LipSync_Setup, procedural, std::string("procedural"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LipSync_Setup, ict, std::string("ict"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LipSync_Frame, procedural, std::string("procedural"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LipSync_Frame, ict, std::string("ict"))->Unit(benchmark::kMillisecond);

}  // namespace
