// Deformed positions (sdk/include/oris/runtime/evaluate_positions_job.h).
#include "oris/runtime/evaluate_positions_job.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "simd_dispatch.h"

namespace oris::runtime {

namespace {

// acc (#V x 3) += sum over the targets with a non-zero weight of weight x its runs' deltas.
ORIS_ALWAYS_INLINE void add_targets_body(const NodeLayout& layout, const float* weights, size_t target_count,
                                         float* acc) {
  const NodeLayout::Run* runs = layout.runs.data();
  const float* run_deltas = layout.run_deltas.data();
  for (size_t k = 0; k < target_count; ++k) {
    const float w = weights[k];
    if (w == 0.0f) continue;
    for (uint32_t r = layout.run_offsets[k]; r < layout.run_offsets[k + 1]; ++r) {
      float* __restrict p = acc + runs[r].first_float;
      const float* __restrict d = run_deltas + runs[r].delta_offset;
      const uint32_t n = runs[r].float_count;
      for (uint32_t i = 0; i < n; ++i) p[i] += w * d[i];
    }
  }
}

// The same loop for AVX2 + FMA and for the baseline target (simd_dispatch.h).
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void add_targets_avx2(const NodeLayout& layout, const float* weights,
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

  if (detail::cpu_has_avx2_fma())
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
