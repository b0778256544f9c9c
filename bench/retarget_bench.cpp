// The creature rig by deformation transfer (deformation_transfer.h): factor the creature's system once,
// then back-substitute every actor blendshape, onto the wide-mouth creature (creature_sculpt.h).
//   BM_Retarget_Rig/procedural: the procedural face (about 7,800 vertices, 60 shapes).
//   BM_Retarget_Rig/ict: ICT-FaceKit (26,719 vertices, 53 shapes), with
//     ORIS_ICT_RIG=<build>/data/ict/ict.rig.json (made by `ctest -R data.ict`), skipped without it.
// The time is one whole rig (factorization + all shapes); counters: factor_ms, ms_per_shape (the
// back-substitutions and right-hand sides alone), shapes.
// A whole clip by retarget_clip (clip_retarget.h; what `oris retarget` runs before compressing):
//   BM_Retarget_Clip/procedural: a 120-frame clip made here on the procedural face (its weights a
//     smooth scripted motion, its raw correctives a smooth field on every vertex of the face);
//   BM_Retarget_Clip/ict: ORIS_RETARGET_CLIP=<a solved ICT clip .glb> (e.g. ict-facecap, 335 frames)
//     with ORIS_ICT_RIG for the description, skipped without them.
// Both onto the wide-mouth creature (a bare neutral: every shape transferred), 2 threads, no lip sync;
// counters: frames, ms_per_frame (the correctives step per frame), factor_ms, shapes_ms.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "oris/gltf/clip.h"
#include "oris/importer/retarget/clip_retarget.h"
#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"

using namespace oris::importer;

namespace {

struct Case {
  oris::importer::BlendshapeRig actor;
  oris::importer::RigDescription desc;
  oris::importer::Vertices creature;
};

std::unique_ptr<Case> make_case(oris::importer::BlendshapeRig rig, oris::importer::RigDescription desc) {
  auto c = std::make_unique<Case>();
  c->actor = std::move(rig);
  c->desc = std::move(desc);
  c->creature = oris::importer::sculpt_wide_mouth(c->actor.neutral, c->desc, "bench").neutral;
  return c;
}

void run_case(benchmark::State& state, const Case& c) {
  using clock = std::chrono::steady_clock;
  double factor_s = 0.0, shapes_s = 0.0;
  for (auto _ : state) {
    const auto start = clock::now();
    const oris::importer::DeformationTransfer transfer(c.actor.neutral, c.creature, c.actor.triangles, c.desc.fixed_vertices);
    const auto factored = clock::now();
    for (const oris::importer::Vertices& delta : c.actor.deltas) {
      oris::importer::Vertices shape = transfer.transfer_delta(delta);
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
    oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
    oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
    return make_case(std::move(rig), std::move(desc));
  }();
  run_case(state, *c);
}
BENCHMARK(BM_Retarget_Rig_procedural)->Name("BM_Retarget_Rig/procedural")->Unit(benchmark::kMillisecond);

void BM_Retarget_Rig_ict(benchmark::State& state) {
  static const std::unique_ptr<Case> c = []() -> std::unique_ptr<Case> {
    const char* path = std::getenv("ORIS_ICT_RIG");
    if (!path || !*path) return nullptr;
    oris::importer::LoadedRig loaded = oris::importer::load_rig(path);
    return make_case(std::move(loaded.rig), std::move(loaded.description));
  }();
  if (!c) {
    state.SkipWithError("set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/)");
    return;
  }
  run_case(state, *c);
}
BENCHMARK(BM_Retarget_Rig_ict)->Name("BM_Retarget_Rig/ict")->Unit(benchmark::kMillisecond);

struct ClipCase {
  oris::gltf::Clip clip;           // the actor's
  oris::importer::BlendshapeRig creature;    // the wide-mouth neutral, no shapes (all transferred)
  oris::importer::RigDescription desc;
};

std::unique_ptr<ClipCase> make_clip_case(oris::gltf::Clip clip, const oris::importer::RigDescription& desc) {
  auto c = std::make_unique<ClipCase>();
  c->desc = desc;
  oris::importer::Vertices actor(static_cast<Eigen::Index>(clip.mesh.vertex_count()), 3);
  for (size_t i = 0; i < clip.mesh.positions.size(); ++i) actor.data()[i] = clip.mesh.positions[i] / desc.unit_m;
  c->creature.neutral = oris::importer::sculpt_wide_mouth(actor, desc, "bench").neutral;
  c->creature.unit_m = desc.unit_m;
  c->creature.triangles.resize(static_cast<Eigen::Index>(clip.mesh.triangle_count()), 3);
  for (size_t i = 0; i < clip.mesh.indices.size(); ++i) c->creature.triangles.data()[i] = int(clip.mesh.indices[i]);
  c->clip = std::move(clip);
  return c;
}

void run_clip_case(benchmark::State& state, const ClipCase& c) {
  oris::importer::ClipRetargetOptions options;
  options.threads = 2;
  options.actor_description = &c.desc;
  double correctives_s = 0.0, factor_s = 0.0, shapes_s = 0.0;
  for (auto _ : state) {
    const oris::importer::ClipRetargetResult r = oris::importer::retarget_clip(c.clip, c.creature, "actor.glb", "creature.glb", options);
    benchmark::DoNotOptimize(r.creature.mesh.positions.data());
    correctives_s += r.correctives_s;
    factor_s += r.factor_s;
    shapes_s += r.shapes_s;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["frames"] = c.clip.frame_count;
  state.counters["ms_per_frame"] = 1e3 * correctives_s / iterations / c.clip.frame_count;
  state.counters["factor_ms"] = 1e3 * factor_s / iterations;
  state.counters["shapes_ms"] = 1e3 * shapes_s / iterations;
}

// The procedural face as a 120-frame clip: weights sin-driven in [0, 1], correctives a smooth field.
oris::gltf::Clip procedural_clip(const oris::importer::BlendshapeRig& rig, double unit_m) {
  constexpr int kFrames = 120;
  oris::gltf::Clip clip;
  clip.mesh.name = "actor";
  for (Eigen::Index i = 0; i < rig.neutral.size(); ++i)
    clip.mesh.positions.push_back(float(rig.neutral.data()[i] * unit_m));
  for (Eigen::Index i = 0; i < rig.triangles.size(); ++i)
    clip.mesh.indices.push_back(uint32_t(rig.triangles.data()[i]));
  clip.mesh.target_names = rig.shape_names;
  for (const oris::importer::Vertices& d : rig.deltas) {
    std::vector<float> delta;
    for (Eigen::Index i = 0; i < d.size(); ++i) delta.push_back(float(d.data()[i] * unit_m));
    clip.mesh.target_deltas.push_back(std::move(delta));
  }
  clip.frame_count = kFrames;
  for (int f = 0; f < kFrames; ++f)
    for (int k = 0; k < rig.shape_count(); ++k)
      clip.weights.push_back(float(0.5 + 0.5 * std::sin(0.11 * f + 0.7 * k)) * (k % 3 == 0 ? 1.0f : 0.0f));
  oris::gltf::ClipCorrectives& c = clip.correctives.emplace();
  for (int v = 0; v < rig.vertex_count(); ++v) c.vertices.push_back(uint32_t(v));
  for (int f = 0; f < kFrames; ++f)
    for (int v = 0; v < rig.vertex_count(); ++v)
      for (int a = 0; a < 3; ++a)
        c.deltas.push_back(float(2e-4 * std::sin(0.05 * f + 40.0 * rig.neutral(v, a) * unit_m + a)));
  return clip;
}

void BM_Retarget_Clip_procedural(benchmark::State& state) {
  static const std::unique_ptr<ClipCase> c = [] {
    const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
    const oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
    return make_clip_case(procedural_clip(rig, rig.unit_m), desc);
  }();
  run_clip_case(state, *c);
}
BENCHMARK(BM_Retarget_Clip_procedural)->Name("BM_Retarget_Clip/procedural")->Unit(benchmark::kMillisecond);

void BM_Retarget_Clip_ict(benchmark::State& state) {
  static const std::unique_ptr<ClipCase> c = []() -> std::unique_ptr<ClipCase> {
    const char* clip = std::getenv("ORIS_RETARGET_CLIP");
    const char* rig = std::getenv("ORIS_ICT_RIG");
    if (!clip || !*clip || !rig || !*rig) return nullptr;
    return make_clip_case(oris::gltf::read_clip(clip, "actor"), oris::importer::read_rig_description(rig));
  }();
  if (!c) {
    state.SkipWithError("set ORIS_RETARGET_CLIP to a solved ICT clip .glb and ORIS_ICT_RIG to its ict.rig.json");
    return;
  }
  run_clip_case(state, *c);
}
BENCHMARK(BM_Retarget_Clip_ict)->Name("BM_Retarget_Clip/ict")->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
