// Deformed positions (sdk/include/oris/runtime/evaluate_positions_job.h).
#include "oris/runtime/evaluate_positions_job.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "simd_dispatch.h"

namespace oris::runtime {

namespace {

// acc (#V x 3) += sum over the targets with a non-negligible weight of weight x its runs' deltas.
ORIS_ALWAYS_INLINE void add_targets_body(const NodeLayout& layout, const float* weights, size_t target_count,
                                         float* acc) {
  const NodeLayout::Run* runs = layout.runs.data();
  const NodeLayout::Run* runs8 = layout.runs8.data();
  const int16_t* codes = layout.run_codes.data();
  const int8_t* codes8 = layout.run_codes8.data();
  const NodeLayout::Run* float_runs = layout.float_runs.data();
  const float* float_deltas = layout.float_run_deltas.data();
  for (size_t k = 0; k < target_count; ++k) {
    const float w = weights[k];
    // Skipped: it would add less than its quantization bound (a NaN weight is not skipped).
    if (std::fabs(w) < layout.target_negligible_weight[k]) continue;
    for (uint32_t r = layout.run_offsets[k]; r < layout.run_offsets[k + 1]; ++r) {
      float* __restrict p = acc + runs[r].first_float;
      const int16_t* __restrict d = codes + runs[r].code_offset;
      const float ws = w * runs[r].scale;
      const uint32_t n = runs[r].float_count;
      for (uint32_t i = 0; i < n; ++i) p[i] += ws * float(d[i]);
    }
    for (uint32_t r = layout.float_run_offsets[k]; r < layout.float_run_offsets[k + 1]; ++r) {
      float* __restrict p = acc + float_runs[r].first_float;
      const float* __restrict d = float_deltas + float_runs[r].code_offset;
      const uint32_t n = float_runs[r].float_count;
      for (uint32_t i = 0; i < n; ++i) p[i] += w * d[i];
    }
    for (uint32_t r = layout.run8_offsets[k]; r < layout.run8_offsets[k + 1]; ++r) {
      float* __restrict p = acc + runs8[r].first_float;
      const int8_t* __restrict d = codes8 + runs8[r].code_offset;
      const float ws = w * runs8[r].scale;
      const uint32_t n = runs8[r].float_count;
      for (uint32_t i = 0; i < n; ++i) p[i] += ws * float(d[i]);
    }
  }
}

// The same loop for AVX-512, for AVX2 + FMA and for the baseline target (simd_dispatch.h).
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void add_targets_avx2(const NodeLayout& layout, const float* weights,
                                                         size_t target_count, float* acc) {
  add_targets_body(layout, weights, target_count, acc);
}

ORIS_TARGET_AVX512 ORIS_NOINLINE void add_targets_avx512(const NodeLayout& layout, const float* weights,
                                                         size_t target_count, float* acc) {
  add_targets_body(layout, weights, target_count, acc);
}

ORIS_NOINLINE void add_targets_baseline(const NodeLayout& layout, const float* weights, size_t target_count,
                                        float* acc) {
  add_targets_body(layout, weights, target_count, acc);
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
  std::memcpy(acc, node->positions().data(), 3 * vertex_count * sizeof(float));

  if (detail::cpu_has_avx512())
    add_targets_avx512(node->layout(), weights.data(), weights.size(), acc);
  else if (detail::cpu_has_avx2_fma())
    add_targets_avx2(node->layout(), weights.data(), weights.size(), acc);
  else
    add_targets_baseline(node->layout(), weights.data(), weights.size(), acc);

  if (!corrective0.empty() && corrective_amount != 0.0f) {
    const uint32_t* cv = node->correctives().vertices.data();
    const size_t count = node->corrective_vertex_count();
    const float* c0 = corrective0.data();
    if (corrective_blend == 0.0f) {
      for (size_t i = 0; i < count; ++i) {
        float* p = acc + 3 * size_t(cv[i]);
        for (int j = 0; j < 3; ++j) p[j] += corrective_amount * c0[3 * i + j];
      }
    } else {
      const float* c1 = corrective1.data();
      const float a = corrective_blend, b = 1.0f - corrective_blend;
      for (size_t i = 0; i < count; ++i) {
        float* p = acc + 3 * size_t(cv[i]);
        for (int j = 0; j < 3; ++j) p[j] += corrective_amount * (b * c0[3 * i + j] + a * c1[3 * i + j]);
      }
    }
  }

  if (acc != positions.data())
    for (size_t v = 0; v < vertex_count; ++v) std::memcpy(positions[v], acc + 3 * v, 3 * sizeof(float));
  return true;
}

}  // namespace oris::runtime
