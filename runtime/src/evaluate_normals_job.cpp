// Vertex normals of the deformed mesh (sdk/include/oris/runtime/evaluate_normals_job.h).
#include "oris/runtime/evaluate_normals_job.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "float4.h"
#include "node_layout.h"
#include "simd_dispatch.h"

namespace oris::runtime {

namespace {

// Where the normals go: packed (x y z per vertex, in order) or at any byte stride.
struct PackedNormals {
  float* normals;  // #V x 3
  static constexpr bool kPacked = true;
  ORIS_ALWAYS_INLINE float* operator()(uint32_t v) const { return normals + 3 * size_t(v); }
};
struct StridedNormals {
  const StridedSpan<float>* normals;
  static constexpr bool kPacked = false;
  ORIS_ALWAYS_INLINE float* operator()(uint32_t v) const { return (*normals)[v]; }
};

// Where the changing normals' sums accumulate: four floats a vertex in the job's scratch (one 16-byte
// load and store per corner), or the three floats of the output normal itself (no scratch). Both add the
// same lanes in the same order, so they give the same bits.
struct ScratchSums {
  float* sums;  // #V x 4
  ORIS_ALWAYS_INLINE void zero(uint32_t first, uint32_t count) const {
    std::memset(at(first), 0, 4 * size_t(count) * sizeof(float));
  }
  ORIS_ALWAYS_INLINE float* at(uint32_t v) const { return sums + 4 * size_t(v); }
  ORIS_ALWAYS_INLINE detail::Float4 load(uint32_t v) const { return detail::load4(at(v)); }
  ORIS_ALWAYS_INLINE void store(uint32_t v, detail::Float4 s) const { detail::store4(at(v), s); }
};
template <class NormalOf>
struct OutputSums {
  NormalOf normal_of;
  ORIS_ALWAYS_INLINE void zero(uint32_t first, uint32_t count) const {
    for (uint32_t v = first; v < first + count; ++v) std::memset(normal_of(v), 0, 3 * sizeof(float));
  }
  ORIS_ALWAYS_INLINE float* at(uint32_t v) const { return normal_of(v); }
  ORIS_ALWAYS_INLINE detail::Float4 load(uint32_t v) const { return detail::load3(at(v)); }
  ORIS_ALWAYS_INLINE void store(uint32_t v, detail::Float4 s) const { detail::store3(at(v), s); }
};

// The changing normals (NodeLayout::normal_vertices) of a node: each vertex's static sum (zero for most), plus each
// moving triangle's (p1 - p0) x (p2 - p0) added to its three corners (in mesh order, so the corners are
// near each other in memory), then normalized into the output ((0, 0, 1) where the sum is zero or not
// finite). `position` maps a vertex to its position in lanes 0..2, `sums` holds the sums (ScratchSums,
// OutputSums), `normal_of` maps a vertex to its first output normal float.
// The closures come by value: kept in registers, not reloaded from memory after each store.
template <class Positions, class Sums, class NormalOf>
ORIS_ALWAYS_INLINE void changing_normals(const NodeLayout& layout, const Positions position, const Sums sums,
                                         const NormalOf normal_of) {
  const std::vector<uint32_t>& runs = layout.normal_vertex_runs;  // (first, count) pairs
  for (size_t r = 0; r + 1 < runs.size(); r += 2) sums.zero(runs[r], runs[r + 1]);
  const float* static_sums = layout.normal_static_sums.data();
  for (size_t i = 0; i < layout.normal_static_vertices.size(); ++i)  // 0 + s is s: as if they started at s
    sums.store(layout.normal_static_vertices[i], detail::load3(static_sums + 3 * i));

  const uint32_t* quad = layout.moving_quads.data();
  const size_t quads = layout.moving_quads.size() / 4;
  for (size_t q = 0; q < quads; ++q, quad += 4) {  // (a, b, c) and (a, c, d): a and c take both normals
    const detail::Float4 pa = position(quad[0]), pb = position(quad[1]), pc = position(quad[2]),
                         pd = position(quad[3]);
    const detail::Float4 n1 = detail::triangle_normal(pa, pb, pc), n2 = detail::triangle_normal(pa, pc, pd);
    const detail::Float4 both = n1 + n2;
    sums.store(quad[0], sums.load(quad[0]) + both);
    sums.store(quad[1], sums.load(quad[1]) + n1);
    sums.store(quad[2], sums.load(quad[2]) + both);
    sums.store(quad[3], sums.load(quad[3]) + n2);
  }
  const uint32_t* tri = layout.moving_triangles.data();
  const size_t triangles = layout.moving_triangles.size() / 3;
  for (size_t f = 0; f < triangles; ++f, tri += 3) {
    const detail::Float4 n = detail::triangle_normal(position(tri[0]), position(tri[1]), position(tri[2]));
    for (int corner = 0; corner < 3; ++corner) sums.store(tri[corner], sums.load(tri[corner]) + n);
  }

  // Normalized four consecutive vertices at a time (a run's last few: zero sums in the missing lanes,
  // not written): transposed to x, y and z lanes, and packed output written as three 16-byte stores.
  const detail::Float4 none = detail::splat(0.0f);
  for (size_t r = 0; r + 1 < runs.size(); r += 2) {
    const uint32_t end = runs[r] + runs[r + 1];
    for (uint32_t v = runs[r]; v < end; v += 4) {
      const uint32_t k = end - v < 4 ? end - v : 4;
      detail::Float4 x, y, z;
      detail::transpose3(sums.load(v), k > 1 ? sums.load(v + 1) : none, k > 2 ? sums.load(v + 2) : none,
                         k > 3 ? sums.load(v + 3) : none, x, y, z);
      detail::normalize3(x, y, z);
      if (NormalOf::kPacked && k == 4) {
        detail::store_interleaved3(normal_of(v), x, y, z);
        continue;
      }
      for (uint32_t i = 0; i < k; ++i) {
        float* n = normal_of(v + i);
        n[0] = x[i];
        n[1] = y[i];
        n[2] = z[i];
      }
    }
  }
}

// changing_normals compiled for AVX-512, for AVX2 + FMA and for the baseline target (simd_dispatch.h); packed and
// strided buffers take the same build, so they give the same bits.
template <class Positions, class Sums, class NormalOf>
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void changing_normals_avx2(const NodeLayout& layout, const Positions& position,
                                                              const Sums& sums, const NormalOf& normal_of) {
  changing_normals(layout, position, sums, normal_of);
}

template <class Positions, class Sums, class NormalOf>
ORIS_TARGET_AVX512 ORIS_NOINLINE void changing_normals_avx512(const NodeLayout& layout, const Positions& position,
                                                              const Sums& sums, const NormalOf& normal_of) {
  changing_normals(layout, position, sums, normal_of);
}

template <class Positions, class Sums, class NormalOf>
ORIS_NOINLINE void changing_normals_baseline(const NodeLayout& layout, const Positions& position, const Sums& sums,
                                             const NormalOf& normal_of) {
  changing_normals(layout, position, sums, normal_of);
}

template <class Positions, class Sums, class NormalOf>
void changing_normals_best(const NodeLayout& layout, const Positions& position, const Sums& sums,
                           const NormalOf& normal_of) {
  if (detail::cpu_has_avx512())
    changing_normals_avx512(layout, position, sums, normal_of);
  else if (detail::cpu_has_avx2_fma())
    changing_normals_avx2(layout, position, sums, normal_of);
  else
    changing_normals_baseline(layout, position, sums, normal_of);
}

template <class Positions, class NormalOf>
void changing_normals_with(const NodeLayout& layout, const Positions& position, float* scratch,
                           const NormalOf& normal_of) {
  if (scratch)
    changing_normals_best(layout, position, ScratchSums{scratch}, normal_of);
  else
    changing_normals_best(layout, position, OutputSums<NormalOf>{normal_of}, normal_of);
}

template <class Positions>
void changing_normals_into(const NodeLayout& layout, const Positions& position, float* scratch,
                           const StridedSpan<float>& normals) {
  if (normals.is_packed(3))
    changing_normals_with(layout, position, scratch, PackedNormals{normals.data()});
  else
    changing_normals_with(layout, position, scratch, StridedNormals{&normals});
}

}  // namespace

bool EvaluateNormalsJob::Validate() const {
  if (!node) return false;
  const size_t vertex_count = node->vertex_count();
  return positions.size() == vertex_count && positions.valid_for(3) && normals.size() == vertex_count &&
         normals.valid_for(3) &&
         static_cast<const void*>(positions.data()) != static_cast<const void*>(normals.data()) &&
         (scratch.empty() || (scratch.data() && scratch.size() == 4 * vertex_count));
}

bool EvaluateNormalsJob::Run() const {
  if (!Validate()) return false;
  const NodeLayout& layout = node_layout(*node);
  const float* neutral = layout.neutral_normals.data();
  const std::vector<uint32_t>& keep = layout.neutral_normal_runs;  // (first, count) pairs
  for (size_t r = 0; r + 1 < keep.size(); r += 2) {
    const size_t first = keep[r], count = keep[r + 1];
    if (normals.is_packed(3))
      std::memcpy(normals.data() + 3 * first, neutral + 3 * first, 3 * count * sizeof(float));
    else
      for (size_t v = first; v < first + count; ++v) std::memcpy(normals[v], neutral + 3 * v, 3 * sizeof(float));
  }

  float* sums = scratch.size() == 4 * node->vertex_count() ? scratch.data() : nullptr;
  if (positions.is_packed(3)) {
    // Four floats from each vertex's first (the fourth is the next vertex's x, unused), except the last
    // vertex's three, which end the buffer.
    const float* p = positions.data();
    const uint32_t last = uint32_t(node->vertex_count() - 1);
    if (layout.moving_triangles_use_last_vertex)
      changing_normals_into(
          layout,
          [p, last](uint32_t v) { return v < last ? detail::load4(p + 3 * size_t(v)) : detail::load3(p + 3 * size_t(v)); },
          sums, normals);
    else
      changing_normals_into(layout, [p](uint32_t v) { return detail::load4(p + 3 * size_t(v)); }, sums, normals);
  } else {
    changing_normals_into(layout, [this](uint32_t v) { return detail::load3(positions[v]); }, sums, normals);
  }
  return true;
}

}  // namespace oris::runtime
