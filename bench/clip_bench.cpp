// The performance clip container (oris_gltf clip.h), raw codec, on a clip of ICT-FaceKit's size with
// synthetic values: 26,719 vertices, 53 targets, 335 frames, correctives on 9,883 vertices (~49 MB).
//   BM_Clip_Encode/ict: encode_clip_glb, Clip -> .glb bytes.
//   BM_Clip_Decode/ict: read_clip_from_memory, .glb bytes -> Clip (every range checked).
#include <benchmark/benchmark.h>

#include <random>

#include "oris/gltf/clip.h"

namespace {

using oris::gltf::Clip;

const Clip& ict_sized_clip() {
  static const Clip clip = [] {
    constexpr size_t kVertices = 26719, kTargets = 53, kFrames = 335, kCorrectiveVertices = 9883;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> metres(-0.01f, 0.01f);
    Clip c;
    for (size_t i = 0; i < kVertices * 3; ++i) c.mesh.positions.push_back(10 * metres(rng));
    for (uint32_t i = 0; i + 2 < kVertices; ++i) c.mesh.indices.insert(c.mesh.indices.end(), {i, i + 1, i + 2});
    for (size_t t = 0; t < kTargets; ++t) {
      c.mesh.target_names.push_back("shape_" + std::to_string(t));
      std::vector<float> deltas(kVertices * 3, 0.0f);
      for (size_t i = t % 7; i < deltas.size(); i += 4) deltas[i] = metres(rng);  // dense: most vertices move
      c.mesh.target_deltas.push_back(std::move(deltas));
    }
    c.time_origin_frame = c.start_frame = 1001;
    c.frame_count = static_cast<int>(kFrames);
    for (size_t i = 0; i < kFrames * kTargets; ++i) c.weights.push_back(0.5f + 50 * metres(rng));
    c.correctives.emplace();
    for (uint32_t v = 0; v < kCorrectiveVertices; ++v) c.correctives->vertices.push_back(v * 2);
    c.correctives->deltas.resize(kFrames * kCorrectiveVertices * 3);
    for (float& d : c.correctives->deltas) d = 0.1f * metres(rng);
    return c;
  }();
  return clip;
}

void BM_Clip_Encode(benchmark::State& state) {
  const Clip& clip = ict_sized_clip();
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string glb = oris::gltf::encode_clip_glb(clip);
    bytes = glb.size();
    benchmark::DoNotOptimize(glb.data());
  }
  state.counters["MB"] = double(bytes) / 1e6;
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes));
}
BENCHMARK(BM_Clip_Encode)->Name("BM_Clip_Encode/ict")->Unit(benchmark::kMillisecond);

void BM_Clip_Decode(benchmark::State& state) {
  const std::string glb = oris::gltf::encode_clip_glb(ict_sized_clip());
  for (auto _ : state) {
    const Clip clip = oris::gltf::read_clip_from_memory(glb, "ict_clip.glb");
    benchmark::DoNotOptimize(clip.weights.data());
  }
  state.counters["MB"] = double(glb.size()) / 1e6;
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(glb.size()));
}
BENCHMARK(BM_Clip_Decode)->Name("BM_Clip_Decode/ict")->Unit(benchmark::kMillisecond);

}  // namespace
