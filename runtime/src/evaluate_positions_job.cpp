// Deformed positions (sdk/include/oris/runtime/evaluate_positions_job.h).
#include "oris/runtime/evaluate_positions_job.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "node_layout.h"
#include "simd_dispatch.h"

#if ORIS_SIMD_DISPATCH
#include <immintrin.h>
#endif

namespace oris::runtime {

namespace {

// One run's multiply-add p[0 .. n) += ws x d[0 .. n), scalar (the baseline build, and nodes of fewer
// floats than a block, whose runs are unpadded).
template <class Code>
ORIS_ALWAYS_INLINE void add_run_scalar(float* __restrict p, const Code* __restrict d, uint32_t n, float ws) {
  for (uint32_t i = 0; i < n; ++i) p[i] += ws * float(d[i]);
}

// The runs [begin, end) of one kind in one tile (NodeLayout), the targets with a non-negligible weight
// only; `add_run` does one run's multiply-add.
template <class Code, class AddRun>
ORIS_ALWAYS_INLINE void add_tile_runs_body(const NodeLayout::Run* runs, uint32_t begin, uint32_t end, const Code* codes,
                                           const float* negligible, const float* weights, float* acc,
                                           const AddRun& add_run) {
  for (uint32_t r = begin; r < end; ++r) {
    const NodeLayout::Run& run = runs[r];
    const float w = weights[run.target];
    // Skipped: it would add less than its quantization bound (a NaN weight is not skipped).
    if (std::fabs(w) < negligible[run.target]) continue;
    add_run(acc + run.first_float, codes + run.code_offset, run.float_count, w * run.scale);
  }
}

template <class Code>
ORIS_NOINLINE void add_tile_runs_baseline(const NodeLayout::Run* runs, uint32_t begin, uint32_t end, const Code* codes,
                                          const float* negligible, const float* weights, float* acc) {
  add_tile_runs_body(runs, begin, end, codes, negligible, weights, acc,
                     [](float* p, const Code* d, uint32_t n, float ws) { add_run_scalar(p, d, n, ws); });
}

#if ORIS_SIMD_DISPATCH
// 8 codes as 8 floats (one AVX2 register).
ORIS_TARGET_AVX2_FMA inline __m256 block_deltas(const int16_t* d) {
  return _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(d))));
}
ORIS_TARGET_AVX2_FMA inline __m256 block_deltas(const int8_t* d) {
  return _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(d))));
}
ORIS_TARGET_AVX2_FMA inline __m256 block_deltas(const float* d) { return _mm256_loadu_ps(d); }

// A run's weight x scale into *ws, or false when the run is skipped (as in add_tile_runs_body).
ORIS_ALWAYS_INLINE bool run_scale(const NodeLayout::Run& run, const float* negligible, const float* weights, float* ws) {
  const float w = weights[run.target];
  *ws = w * run.scale;
  return !(std::fabs(w) < negligible[run.target]);
}

// An unpadded run (a node of fewer floats than a block), one fused multiply-add per float; false for a
// padded run.
template <class Code>
ORIS_ALWAYS_INLINE bool add_unpadded_run(float* p, const Code* d, uint32_t n, float ws) {
  if (n % NodeLayout::kRunBlockFloats == 0) return false;
  for (uint32_t i = 0; i < n; ++i) p[i] = std::fma(ws, float(d[i]), p[i]);
  return true;
}

// The AVX2 + FMA build (8-lane blocks: the runs' padding unit).
// Each block is one fused multiply-add, fma(ws, d, p), like the contraction of the scalar expression.
template <class Code>
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void add_tile_runs_avx2(const NodeLayout::Run* runs, uint32_t begin, uint32_t end,
                                                         const Code* codes, const float* negligible,
                                                         const float* weights, float* acc) {
  static_assert(NodeLayout::kRunBlockFloats == 8, "a block is one AVX2 register");
  for (uint32_t r = begin; r < end; ++r) {
    float scale = 0;
    if (!run_scale(runs[r], negligible, weights, &scale)) continue;
    float* p = acc + runs[r].first_float;
    const Code* d = codes + runs[r].code_offset;
    const uint32_t n = runs[r].float_count;
    if (add_unpadded_run(p, d, n, scale)) continue;
    const __m256 ws = _mm256_set1_ps(scale);
#pragma GCC unroll 4
    for (uint32_t b = 0; b < n; b += NodeLayout::kRunBlockFloats)
      _mm256_storeu_ps(p + b, _mm256_fmadd_ps(ws, block_deltas(d + b), _mm256_loadu_ps(p + b)));
  }
}

// 16 codes as 16 floats (one AVX-512 register). GCC 12's AVX-512 conversion intrinsics start from an
// "undefined" register that -Wmaybe-uninitialized reports inside the header (a known false positive).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
ORIS_TARGET_AVX512 inline __m512 block16_deltas(const int16_t* d) {
  return _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(d))));
}
ORIS_TARGET_AVX512 inline __m512 block16_deltas(const int8_t* d) {
  return _mm512_cvtepi32_ps(_mm512_cvtepi8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(d))));
}
ORIS_TARGET_AVX512 inline __m512 block16_deltas(const float* d) { return _mm512_loadu_ps(d); }
#pragma GCC diagnostic pop

// The AVX-512 build: two 8-float blocks per fused multiply-add where a run has them, the same
// per-element fma(ws, d, p) as the AVX2 build (same bits), half the instructions.
template <class Code>
ORIS_TARGET_AVX512 ORIS_NOINLINE void add_tile_runs_avx512(const NodeLayout::Run* runs, uint32_t begin, uint32_t end,
                                                           const Code* codes, const float* negligible,
                                                           const float* weights, float* acc) {
  for (uint32_t r = begin; r < end; ++r) {
    float scale = 0;
    if (!run_scale(runs[r], negligible, weights, &scale)) continue;
    float* p = acc + runs[r].first_float;
    const Code* d = codes + runs[r].code_offset;
    const uint32_t n = runs[r].float_count;
    if (add_unpadded_run(p, d, n, scale)) continue;
    const __m512 ws16 = _mm512_set1_ps(scale);
    uint32_t b = 0;
#pragma GCC unroll 2
    for (; b + 16 <= n; b += 16)
      _mm512_storeu_ps(p + b, _mm512_fmadd_ps(ws16, block16_deltas(d + b), _mm512_loadu_ps(p + b)));
    if (b < n) _mm256_storeu_ps(p + b, _mm256_fmadd_ps(_mm256_set1_ps(scale), block_deltas(d + b), _mm256_loadu_ps(p + b)));
  }
}
#endif

// The runs of one kind in one tile, in the build the CPU takes (simd_dispatch.h).
template <class Code>
void add_tile_runs(const NodeLayout::Run* runs, uint32_t begin, uint32_t end, const Code* codes,
                   const float* negligible, const float* weights, float* acc) {
#if ORIS_SIMD_DISPATCH
  if (detail::cpu_has_avx512()) return add_tile_runs_avx512(runs, begin, end, codes, negligible, weights, acc);
  if (detail::cpu_has_avx2_fma()) return add_tile_runs_avx2(runs, begin, end, codes, negligible, weights, acc);
#endif
  add_tile_runs_baseline(runs, begin, end, codes, negligible, weights, acc);
}

// acc += amount x ((1 - blend) c0 + blend c1) on corrective vertices [i0, i1) (cv: their vertex indices;
// c1 null: c0 alone). Baseline code (no FMA contraction), so the player's fused blend gives the bits
// of DecodeCorrectivesJob's blend followed by this job.
void add_corrective(const uint32_t* cv, uint32_t i0, uint32_t i1, const float* c0, const float* c1, float blend,
                    float amount, float* acc) {
  if (!c1) {
    for (uint32_t i = i0; i < i1; ++i) {
      float* p = acc + 3 * size_t(cv[i]);
      for (int j = 0; j < 3; ++j) p[j] += amount * c0[3 * i + j];
    }
    return;
  }
  const float a = blend, b = 1.0f - blend;
  for (uint32_t i = i0; i < i1; ++i) {
    float* p = acc + 3 * size_t(cv[i]);
    for (int j = 0; j < 3; ++j) p[j] += amount * (b * c0[3 * i + j] + a * c1[3 * i + j]);
  }
}

// acc = neutral + sum_k w_k target_k + amount x the blended corrective, tile by tile: the tile's
// positions (12 KB) stay in L1 while its runs stream through once.
void evaluate_tiles(const ClipNode& node, const float* weights, const float* c0, const float* c1, float blend,
                    float amount, float* acc) {
  const NodeLayout& layout = node_layout(node);
  const float* neutral = node.positions().data();
  const float* negligible = layout.target_negligible_weight.data();
  const size_t vertex_count = node.vertex_count();
  const uint32_t* cv = node.correctives().vertices.data();
  const size_t tiles = layout.tile_run_offsets.size() - 1;
  for (size_t tile = 0; tile < tiles; ++tile) {
    const size_t v0 = tile * NodeLayout::kTileVertices;
    const size_t v1 = std::min(vertex_count, v0 + NodeLayout::kTileVertices);
    std::memcpy(acc + 3 * v0, neutral + 3 * v0, 3 * (v1 - v0) * sizeof(float));
    add_tile_runs(layout.runs.data(), layout.tile_run_offsets[tile], layout.tile_run_offsets[tile + 1],
                  layout.run_codes.data(), negligible, weights, acc);
    add_tile_runs(layout.float_runs.data(), layout.tile_float_run_offsets[tile], layout.tile_float_run_offsets[tile + 1],
                  layout.float_run_deltas.data(), negligible, weights, acc);
    add_tile_runs(layout.runs8.data(), layout.tile_run8_offsets[tile], layout.tile_run8_offsets[tile + 1],
                  layout.run_codes8.data(), negligible, weights, acc);
    if (c0 && amount != 0.0f)
      add_corrective(cv, layout.tile_corrective_offsets[tile], layout.tile_corrective_offsets[tile + 1], c0, c1, blend,
                     amount, acc);
  }
}

}  // namespace

bool EvaluatePositionsJob::Validate() const {
  if (!node || weights.size() != node->target_count() || (!weights.empty() && !weights.data())) return false;
  const size_t vertex_count = node->vertex_count();
  if (positions.size() != vertex_count || !positions.valid_for(3)) return false;
  if (!positions.is_packed(3) && (scratch.size() != 3 * vertex_count || !scratch.data())) return false;
  if (!std::isfinite(corrective_blend) || corrective_blend < 0 || corrective_blend > 1) return false;
  if (!std::isfinite(corrective_amount)) return false;
  if (corrective0.empty()) return true;
  const size_t floats = 3 * node->corrective_vertex_count();
  if (floats == 0 || corrective0.size() != floats || !corrective0.data()) return false;
  return corrective_blend == 0 || (corrective1.size() == floats && corrective1.data());
}

bool EvaluatePositionsJob::Run() const {
  if (!Validate()) return false;
  const size_t vertex_count = node->vertex_count();
  float* const acc = positions.is_packed(3) ? positions.data() : scratch.data();
  const float* c0 = corrective0.empty() ? nullptr : corrective0.data();
  const float* c1 = corrective_blend == 0.0f ? nullptr : corrective1.data();
  evaluate_tiles(*node, weights.data(), c0, c1, corrective_blend, corrective_amount, acc);

  if (acc != positions.data())
    for (size_t v = 0; v < vertex_count; ++v) std::memcpy(positions[v], acc + 3 * v, 3 * sizeof(float));
  return true;
}

}  // namespace oris::runtime
