// The GPU path's data for one clip node: what a GL 3.3 vertex shader (gpu_morph_shaders.h) needs to
// morph the node's mesh and recompute its normals on the GPU, built once from a ClipNode, plus the
// per-frame list of the targets that move anything (the active targets), filled without allocating.
//
// Layout (every array is what gets uploaded, as is; GL 3.3 buffer textures have no 3-component
// formats, so vec3 data is R32F / R32I with 3 texels per element):
//   deltas            #T x #V x 3 float32, target-major: the delta of target k at vertex v is floats
//                     3 (k #V + v) .. + 2 (metres; zero where the target leaves v alone). A buffer
//                     texture R32F: 12 bytes per target per vertex, 3 #T #V texels (the shader reads
//                     only the active targets' rows).
//   corrective_slots  #V int32: the vertex's row in the node's #C corrective vertices, -1 when the
//                     corrective never moves it (a vertex attribute; 4 bytes per vertex).
//   ring_ranges       #V x 2 int32: first, count into ring_triangles (a vertex attribute; 8 bytes per vertex).
//   ring_triangles    sum of ring counts int32 (= 3 #F): the triangles around each vertex in increasing
//                     order (a buffer texture R32I).
//   triangles         #F x 3 uint32, the node's triangles (a buffer texture R32UI for the normals pass,
//                     and the element buffer of the draw).
// Per frame: the active targets (8 bytes each: index, weight; a buffer texture RG32UI, the weight's
// bits as uint) and the corrective (#C x 3 float32, already blended and scaled; a buffer texture R32F).
// build_gpu_morph_layout allocates (once per node); gpu_active_targets allocates nothing; both read the
// shared clip only, so any thread may call them. C++17, standard library only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

// One target the shader adds: positions += weight x deltas[target].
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
  std::vector<float> deltas;             // #T x #V x 3, metres, target-major
  std::vector<int32_t> corrective_slots; // #V, -1: no corrective
  std::vector<int32_t> ring_ranges;      // #V x 2: first, count
  std::vector<int32_t> ring_triangles;   // 3 #F triangle indices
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
