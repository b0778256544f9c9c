// The GPU path's data for one clip node: the arrays a GL 3.3 vertex shader (gpu_morph_shaders.h) needs
// to morph the node's mesh and recompute its normals, built once from a ClipNode and uploaded as they are
// (vec3 data as R32F / R32I / R32UI buffer textures, 3 texels per element: GL 3.3 has no 3-component
// formats), plus the per-frame list of the targets that move anything, filled without allocating.
// Units: metres. Threads: a layout is read-only once built; both functions keep no state (safe
// concurrently). C++17, standard library only. Buffers, bindings and sizes: docs/render.md, "The GPU layout".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

// One target the shader adds: positions += weight x deltas[target]. 8 bytes, uploaded as a buffer
// texture RG32UI (the weight's bits as uint).
struct GpuActiveTarget {
  uint32_t target = 0;  // index into the node's targets
  float weight = 0;     // after overrides
};

// Weights with |w| <= this are left out of the active list: the error that makes is at most
// epsilon x the largest delta (1e-7 m per metre of delta), far below float precision of a face.
constexpr float kGpuActiveWeightEpsilon = 1e-7f;

struct GpuMorphLayout {
  size_t vertex_count = 0, target_count = 0, triangle_count = 0, corrective_vertex_count = 0;
  std::vector<float> neutral;            // #V x 3, metres (the pass-1 vertex attribute)
  std::vector<float> deltas;             // #T x #V x 3, metres, target-major: target k at vertex v is
                                         // floats 3 (k #V + v) .. + 2 (zero where k leaves v alone)
  std::vector<int32_t> corrective_slots; // #V: the row among the #C corrective vertices, -1: no corrective
  std::vector<int32_t> ring_ranges;      // #V x 2: first, count into ring_triangles
  std::vector<int32_t> ring_triangles;   // 3 #F triangle indices: each vertex's triangles, increasing
  std::vector<uint32_t> triangles;       // #F x 3

  // Bytes the static buffers take on the GPU (everything above).
  size_t gpu_bytes() const;
};

// The node's layout (allocates; once per node, shareable by any number of instances).
GpuMorphLayout build_gpu_morph_layout(const ClipNode& node);

// The targets whose |weight| > epsilon, in increasing target order, into `out` (at least
// weights.size() entries, so every target fits); returns how many. No allocation. Returns 0 and
// writes nothing when `out` is too small.
size_t gpu_active_targets(Span<const float> weights, Span<GpuActiveTarget> out,
                          float epsilon = kGpuActiveWeightEpsilon);

}  // namespace oris::runtime
