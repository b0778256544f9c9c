// Vertex normals of the deformed mesh (sdk/include/oris/runtime/evaluate_normals_job.h).
#include "oris/runtime/evaluate_normals_job.h"

#include <cmath>
#include <cstring>

namespace oris::runtime {

namespace {

// (p1 - p0) x (p2 - p0) of each moving triangle into faces (#D x 3). `Positions` maps a vertex to its
// first float.
template <class Positions>
void face_normals(const uint32_t* tri, size_t triangles, const Positions& position, float* faces) {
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

void normalize_into(float x, float y, float z, float* n) {
  const float length2 = x * x + y * y + z * z;
  if (length2 > 0 && std::isfinite(length2)) {
    const float inverse = 1.0f / std::sqrt(length2);
    n[0] = x * inverse;
    n[1] = y * inverse;
    n[2] = z * inverse;
  } else {
    n[0] = 0;
    n[1] = 0;
    n[2] = 1;
  }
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
    face_normals(layout.moving_triangles.data(), triangles, [p](uint32_t v) { return p + 3 * size_t(v); }, faces);
  } else {
    face_normals(layout.moving_triangles.data(), triangles, [this](uint32_t v) { return positions[v]; }, faces);
  }

  const float* static_sums = layout.normal_static_sums.data();
  const uint32_t* offsets = layout.normal_face_offsets.data();
  const uint32_t* incident = layout.normal_faces.data();
  for (size_t i = 0; i < layout.normal_vertices.size(); ++i) {
    float x = static_sums[3 * i], y = static_sums[3 * i + 1], z = static_sums[3 * i + 2];
    for (uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      const float* f = faces + 3 * size_t(incident[e]);
      x += f[0];
      y += f[1];
      z += f[2];
    }
    normalize_into(x, y, z, normals[layout.normal_vertices[i]]);
  }
  return true;
}

}  // namespace oris::runtime
