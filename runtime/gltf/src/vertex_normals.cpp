// compute_vertex_normals: area-weighted vertex normals, for viewers to shade a written rig.
#include <cmath>

#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf {

std::vector<float> compute_vertex_normals(const std::vector<float>& positions, const std::vector<uint32_t>& indices) {
  const size_t vertex_count = positions.size() / 3;
  std::vector<double> sum(vertex_count * 3, 0.0);  // #V x 3, sum of (twice) face-area-weighted normals
  for (size_t f = 0; f + 2 < indices.size(); f += 3) {
    const uint32_t a = indices[f], b = indices[f + 1], c = indices[f + 2];
    if (a >= vertex_count || b >= vertex_count || c >= vertex_count) continue;
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = double(positions[b * 3 + k]) - positions[a * 3 + k];
      e2[k] = double(positions[c * 3 + k]) - positions[a * 3 + k];
    }
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (uint32_t v : {a, b, c})
      for (int k = 0; k < 3; ++k) sum[v * 3 + k] += n[k];
  }
  std::vector<float> normals(vertex_count * 3);
  for (size_t v = 0; v < vertex_count; ++v) {
    const double* s = &sum[v * 3];
    const double length = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; ++k)
      normals[v * 3 + k] = length > 0 && std::isfinite(length) ? float(s[k] / length) : (k == 2 ? 1.0f : 0.0f);
  }
  return normals;
}

}  // namespace oris::gltf
