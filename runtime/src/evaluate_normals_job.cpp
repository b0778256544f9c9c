// Vertex normals of the deformed mesh (sdk/include/oris/runtime/evaluate_normals_job.h).
#include "oris/runtime/evaluate_normals_job.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "simd_dispatch.h"

namespace oris::runtime {

namespace {

// Vertex normals processed this many at a time: loaded into small arrays first, then one branch-free
// normalization loop over them (it vectorizes: sqrt and divide in SIMD lanes).
constexpr size_t kNormalBlock = 16;

// The changing normals (NodeLayout::normal_vertices) of a node: each vertex's static sum, plus each
// moving triangle's (p1 - p0) x (p2 - p0) added to its three corners (in mesh order, so the corners are
// near each other in memory), then normalized in place ((0, 0, 1) where the sum is zero or not finite).
// `position` maps a vertex to its first position float, `normal_of` to its first normal float.
template <class Positions, class NormalOf>
ORIS_ALWAYS_INLINE void changing_normals(const NodeLayout& layout, const Positions& position,
                                         const NormalOf& normal_of) {
  const float* static_sums = layout.normal_static_sums.data();
  const uint32_t* vertices = layout.normal_vertices.data();
  const size_t count = layout.normal_vertices.size();
  for (size_t i = 0; i < count; ++i) {
    float* n = normal_of(vertices[i]);
    n[0] = static_sums[3 * i];
    n[1] = static_sums[3 * i + 1];
    n[2] = static_sums[3 * i + 2];
  }

  const uint32_t* tri = layout.moving_triangles.data();
  const size_t triangles = layout.moving_triangles.size() / 3;
  for (size_t f = 0; f < triangles; ++f, tri += 3) {
    const float* p0 = position(tri[0]);
    const float* p1 = position(tri[1]);
    const float* p2 = position(tri[2]);
    const float e1x = p1[0] - p0[0], e1y = p1[1] - p0[1], e1z = p1[2] - p0[2];
    const float e2x = p2[0] - p0[0], e2y = p2[1] - p0[1], e2z = p2[2] - p0[2];
    const float fx = e1y * e2z - e1z * e2y;
    const float fy = e1z * e2x - e1x * e2z;
    const float fz = e1x * e2y - e1y * e2x;
    for (int corner = 0; corner < 3; ++corner) {
      float* n = normal_of(tri[corner]);
      n[0] += fx;
      n[1] += fy;
      n[2] += fz;
    }
  }

  float x[kNormalBlock] = {}, y[kNormalBlock] = {}, z[kNormalBlock] = {};
  for (size_t i0 = 0; i0 < count; i0 += kNormalBlock) {
    const size_t block = count - i0 < kNormalBlock ? count - i0 : kNormalBlock;
    for (size_t b = 0; b < block; ++b) {
      const float* n = normal_of(vertices[i0 + b]);
      x[b] = n[0];
      y[b] = n[1];
      z[b] = n[2];
    }
    for (size_t b = 0; b < kNormalBlock; ++b) {  // whole blocks: lanes past `block` are ignored below
      const float length2 = x[b] * x[b] + y[b] * y[b] + z[b] * z[b];
      const bool usable = (length2 > 0) & (length2 <= std::numeric_limits<float>::max());  // false: NaN, inf
      const float inverse = 1.0f / std::sqrt(usable ? length2 : 1.0f);
      const float nx = x[b] * inverse, ny = y[b] * inverse, nz = z[b] * inverse;  // computed, then selected
      x[b] = usable ? nx : 0.0f;
      y[b] = usable ? ny : 0.0f;
      z[b] = usable ? nz : 1.0f;
    }
    for (size_t b = 0; b < block; ++b) {
      float* n = normal_of(vertices[i0 + b]);
      n[0] = x[b];
      n[1] = y[b];
      n[2] = z[b];
    }
  }
}

// changing_normals compiled for AVX-512, for AVX2 + FMA and for the baseline target (simd_dispatch.h); packed and
// strided buffers take the same build, so they give the same bits.
template <class Positions, class NormalOf>
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void changing_normals_avx2(const NodeLayout& layout, const Positions& position,
                                                              const NormalOf& normal_of) {
  changing_normals(layout, position, normal_of);
}

template <class Positions, class NormalOf>
ORIS_TARGET_AVX512 ORIS_NOINLINE void changing_normals_avx512(const NodeLayout& layout, const Positions& position,
                                                              const NormalOf& normal_of) {
  changing_normals(layout, position, normal_of);
}

template <class Positions, class NormalOf>
ORIS_NOINLINE void changing_normals_baseline(const NodeLayout& layout, const Positions& position,
                                             const NormalOf& normal_of) {
  changing_normals(layout, position, normal_of);
}

template <class Positions, class NormalOf>
void changing_normals_best(const NodeLayout& layout, const Positions& position, const NormalOf& normal_of) {
  if (detail::cpu_has_avx512())
    changing_normals_avx512(layout, position, normal_of);
  else if (detail::cpu_has_avx2_fma())
    changing_normals_avx2(layout, position, normal_of);
  else
    changing_normals_baseline(layout, position, normal_of);
}

template <class Positions>
void changing_normals_into(const NodeLayout& layout, const Positions& position, const StridedSpan<float>& normals) {
  if (normals.is_packed(3)) {
    float* n = normals.data();
    changing_normals_best(layout, position, [n](uint32_t v) { return n + 3 * size_t(v); });
  } else {
    changing_normals_best(layout, position, [&normals](uint32_t v) { return normals[v]; });
  }
}

}  // namespace

bool EvaluateNormalsJob::Validate() const {
  if (!node) return false;
  const size_t vertex_count = node->vertex_count();
  return positions.size() == vertex_count && positions.valid_for(3) && normals.size() == vertex_count &&
         normals.valid_for(3) &&
         static_cast<const void*>(positions.data()) != static_cast<const void*>(normals.data()) &&
         (scratch.empty() || (scratch.size() == node->layout().moving_triangles.size() && scratch.data()));
}

bool EvaluateNormalsJob::Run() const {
  if (!Validate()) return false;
  const NodeLayout& layout = node->layout();
  const float* neutral = layout.neutral_normals.data();
  const std::vector<uint32_t>& keep = layout.neutral_normal_runs;  // (first, count) pairs
  for (size_t r = 0; r + 1 < keep.size(); r += 2) {
    const size_t first = keep[r], count = keep[r + 1];
    if (normals.is_packed(3))
      std::memcpy(normals.data() + 3 * first, neutral + 3 * first, 3 * count * sizeof(float));
    else
      for (size_t v = first; v < first + count; ++v) std::memcpy(normals[v], neutral + 3 * v, 3 * sizeof(float));
  }

  if (positions.is_packed(3)) {
    const float* p = positions.data();
    changing_normals_into(layout, [p](uint32_t v) { return p + 3 * size_t(v); }, normals);
  } else {
    changing_normals_into(layout, [this](uint32_t v) { return positions[v]; }, normals);
  }
  return true;
}

}  // namespace oris::runtime
