// Vertex normals of the deformed mesh (sdk/include/oris/runtime/evaluate_normals_job.h).
#include "oris/runtime/evaluate_normals_job.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "simd_dispatch.h"

namespace oris::runtime {

namespace {

// (p1 - p0) x (p2 - p0) of each moving triangle into faces (#D x 3). `Positions` maps a vertex to its
// first float.
template <class Positions>
ORIS_ALWAYS_INLINE void face_normals(const uint32_t* tri, size_t triangles, const Positions& position, float* faces) {
  for (size_t f = 0; f < triangles; ++f, tri += 3, faces += 3) {
    const float* p0 = position(tri[0]);
    const float* p1 = position(tri[1]);
    const float* p2 = position(tri[2]);
    const float e1x = p1[0] - p0[0], e1y = p1[1] - p0[1], e1z = p1[2] - p0[2];
    const float e2x = p2[0] - p0[0], e2y = p2[1] - p0[1], e2z = p2[2] - p0[2];
    faces[0] = e1y * e2z - e1z * e2y;
    faces[1] = e1z * e2x - e1x * e2z;
    faces[2] = e1x * e2y - e1y * e2x;
  }
}

// face_normals compiled for AVX2 + FMA and for the baseline target (simd_dispatch.h); packed and strided
// positions take the same build, so they give the same bits.
template <class Positions>
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void face_normals_avx2(const uint32_t* tri, size_t triangles,
                                                          const Positions& position, float* faces) {
  face_normals(tri, triangles, position, faces);
}

template <class Positions>
ORIS_NOINLINE void face_normals_baseline(const uint32_t* tri, size_t triangles, const Positions& position,
                                         float* faces) {
  face_normals(tri, triangles, position, faces);
}

template <class Positions>
void face_normals_best(const uint32_t* tri, size_t triangles, const Positions& position, float* faces) {
  if (detail::cpu_has_avx2_fma())
    face_normals_avx2(tri, triangles, position, faces);
  else
    face_normals_baseline(tri, triangles, position, faces);
}

// Vertex normals processed this many at a time: the gathers into small arrays first, then one
// branch-free normalization loop over them (it vectorizes: sqrt and divide in SIMD lanes).
constexpr size_t kNormalBlock = 16;

// For each NodeLayout::normal_vertices vertex: its static sum plus its moving triangles' face normals
// (faces, #D x 3), normalized (0, 0, 1 where the sum is zero or not finite) into normal_of(vertex).
template <class NormalOf>
ORIS_ALWAYS_INLINE void vertex_normals(const NodeLayout& layout, const float* faces, const NormalOf& normal_of) {
  const float* static_sums = layout.normal_static_sums.data();
  const uint32_t* offsets = layout.normal_face_offsets.data();
  const uint32_t* incident = layout.normal_faces.data();
  const uint32_t* vertices = layout.normal_vertices.data();
  const size_t count = layout.normal_vertices.size();
  float x[kNormalBlock] = {}, y[kNormalBlock] = {}, z[kNormalBlock] = {};
  for (size_t i0 = 0; i0 < count; i0 += kNormalBlock) {
    const size_t block = count - i0 < kNormalBlock ? count - i0 : kNormalBlock;
    for (size_t b = 0; b < block; ++b) {
      const size_t i = i0 + b;
      float sx = static_sums[3 * i], sy = static_sums[3 * i + 1], sz = static_sums[3 * i + 2];
      for (uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
        const float* f = faces + 3 * size_t(incident[e]);
        sx += f[0];
        sy += f[1];
        sz += f[2];
      }
      x[b] = sx;
      y[b] = sy;
      z[b] = sz;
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

template <class NormalOf>
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void vertex_normals_avx2(const NodeLayout& layout, const float* faces,
                                                            const NormalOf& normal_of) {
  vertex_normals(layout, faces, normal_of);
}

template <class NormalOf>
ORIS_NOINLINE void vertex_normals_baseline(const NodeLayout& layout, const float* faces, const NormalOf& normal_of) {
  vertex_normals(layout, faces, normal_of);
}

template <class NormalOf>
void vertex_normals_best(const NodeLayout& layout, const float* faces, const NormalOf& normal_of) {
  if (detail::cpu_has_avx2_fma())
    vertex_normals_avx2(layout, faces, normal_of);
  else
    vertex_normals_baseline(layout, faces, normal_of);
}

}  // namespace

bool EvaluateNormalsJob::Validate() const {
  if (!node) return false;
  const size_t vertex_count = node->vertex_count();
  return positions.size() == vertex_count && positions.valid_for(3) && normals.size() == vertex_count &&
         normals.valid_for(3) &&
         static_cast<const void*>(positions.data()) != static_cast<const void*>(normals.data()) &&
         scratch.size() == node->layout().moving_triangles.size() && (scratch.empty() || scratch.data());
}

bool EvaluateNormalsJob::Run() const {
  if (!Validate()) return false;
  const NodeLayout& layout = node->layout();
  const size_t vertex_count = node->vertex_count();
  const float* neutral = layout.neutral_normals.data();
  if (normals.is_packed(3))
    std::memcpy(normals.data(), neutral, 3 * vertex_count * sizeof(float));
  else
    for (size_t v = 0; v < vertex_count; ++v) std::memcpy(normals[v], neutral + 3 * v, 3 * sizeof(float));

  const size_t triangles = layout.moving_triangles.size() / 3;
  float* faces = scratch.data();
  if (positions.is_packed(3)) {
    const float* p = positions.data();
    face_normals_best(layout.moving_triangles.data(), triangles, [p](uint32_t v) { return p + 3 * size_t(v); },
                      faces);
  } else {
    face_normals_best(layout.moving_triangles.data(), triangles, [this](uint32_t v) { return positions[v]; },
                      faces);
  }

  if (normals.is_packed(3)) {
    float* n = normals.data();
    vertex_normals_best(layout, faces, [n](uint32_t v) { return n + 3 * size_t(v); });
  } else {
    vertex_normals_best(layout, faces, [this](uint32_t v) { return normals[v]; });
  }
  return true;
}

}  // namespace oris::runtime
