// The GPU path's per-node layout and active target list (sdk/include/oris/runtime/gpu_morph_layout.h).
#include "oris/runtime/gpu_morph_layout.h"

#include <cmath>

namespace oris::runtime {

size_t GpuMorphLayout::gpu_bytes() const {
  return neutral.size() * sizeof(float) + deltas.size() * sizeof(float) + corrective_slots.size() * sizeof(int32_t) +
         ring_ranges.size() * sizeof(int32_t) + ring_triangles.size() * sizeof(int32_t) +
         triangles.size() * sizeof(uint32_t);
}

GpuMorphLayout build_gpu_morph_layout(const ClipNode& node) {
  GpuMorphLayout l;
  const size_t nv = node.vertex_count(), nt = node.target_count(), nf = node.triangle_count();
  l.vertex_count = nv;
  l.target_count = nt;
  l.triangle_count = nf;
  l.corrective_vertex_count = node.corrective_vertex_count();
  l.neutral = node.positions();
  l.triangles = node.triangles();

  const MorphTargets& t = node.targets();
  l.deltas.assign(nt * nv * 3, 0.0f);
  for (size_t k = 0; k < nt; ++k)
    for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; ++e)
      for (size_t c = 0; c < 3; ++c) l.deltas[(k * nv + t.vertices[e]) * 3 + c] = t.deltas[size_t(e) * 3 + c];

  l.corrective_slots.assign(nv, -1);
  const std::vector<uint32_t>& cv = node.correctives().vertices;
  for (size_t i = 0; i < cv.size(); ++i) l.corrective_slots[cv[i]] = int32_t(i);

  // One-ring: counting sort of the triangle corners by vertex (triangles in increasing order per vertex).
  l.ring_ranges.assign(nv * 2, 0);
  for (uint32_t v : l.triangles) ++l.ring_ranges[size_t(v) * 2 + 1];
  int32_t first = 0;
  for (size_t v = 0; v < nv; ++v) {
    l.ring_ranges[v * 2] = first;
    first += l.ring_ranges[v * 2 + 1];
  }
  l.ring_triangles.assign(size_t(first), 0);
  std::vector<int32_t> fill(nv, 0);
  for (size_t f = 0; f < nf; ++f)
    for (size_t c = 0; c < 3; ++c) {
      const uint32_t v = l.triangles[f * 3 + c];
      l.ring_triangles[size_t(l.ring_ranges[size_t(v) * 2] + fill[v]++)] = int32_t(f);
    }
  return l;
}

size_t gpu_active_targets(Span<const float> weights, Span<GpuActiveTarget> out, float epsilon) {
  if (out.size() < weights.size()) return 0;
  size_t n = 0;
  for (size_t k = 0; k < weights.size(); ++k)
    if (std::fabs(weights[k]) > epsilon) out[n++] = GpuActiveTarget{uint32_t(k), weights[k]};
  return n;
}

}  // namespace oris::runtime
