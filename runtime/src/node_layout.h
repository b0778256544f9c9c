// NodeLayout: what Clip::create derives once per node for the CPU jobs' fast path
// (EvaluatePositionsJob, EvaluateNormalsJob): each target's deltas quantized into runs of int16, int8
// or float codes stored tile by tile, and the split of the mesh into the normals that can change and
// those that keep their neutral value. Lengths in metres. Immutable once built, so any number of jobs
// and threads read it at once; node_layout() allocates nothing and cannot fail on a node of a Clip.
//
// Private to oris_runtime (runtime/src, never installed): the runtime's sources include it, and so do
// the tests and benchmarks that check the layout, through the oris_runtime_internal CMake target. An
// engine sees only ClipNode (oris/runtime/clip.h). C++17, standard library only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "oris/runtime/clip.h"

namespace oris::runtime {

struct NodeLayout {
  // Each target as runs of consecutive vertices (short gaps of unmoved vertices filled with zeros),
  // so evaluation is a contiguous multiply-add: floats [first_float, first_float + float_count) of
  // the #V x 3 positions += (weight of `target` x scale) x the run's codes from code_offset.
  //
  // The deltas are quantized, one scale per run (metres per code unit). A target's coarsest step is
  // min(its largest |component|, kMaxQuantizedDeltaM) / 32767; a run whose largest |component| is at
  // most 127 steps takes int8 codes (scale: that largest / 127), at most 32767 steps int16 codes
  // (that largest / 32767), and one holding a larger component keeps its float deltas (float_runs);
  // runs are cut into such pieces block by block (kRunBlockFloats); tiny entries in runs of their own
  // get a fine scale. So every component d of target k that is kept is reproduced within
  // target_max_error_m[k] = min(max |component of target k|, 8 mm) / 65534 (half the coarsest step:
  // at most 0.122 um) plus float rounding (2^-24 |d|): a weight w adds at most |w| times that error to
  // a position.
  //
  // The smallest entries at each vertex are left out while their largest |components| add up to at
  // most kLeftOutBudgetM (1 um; on ICT-FaceKit that is 22% of the entries, mostly 10-100 nm tails), so
  // a vertex is within max |w| x 1 um of the dense sum, plus the per-target bounds above.
  //
  // Runs never cross a tile of kTileVertices vertices (12 KB of positions: they stay in L1), and are
  // stored tile by tile (tile i: runs [tile_run_offsets[i], tile_run_offsets[i + 1]), targets in
  // order, codes in the same order), so positions are evaluated a tile at a time while the codes
  // stream through once.
  static constexpr float kMaxQuantizedDeltaM = 8e-3f;
  static constexpr float kLeftOutBudgetM = 1e-6f;
  static constexpr uint32_t kTileVertices = 1024;
  // Runs are padded with zero codes to whole blocks of kRunBlockFloats (one AVX2 register), so the
  // loop has no remainder (a node of fewer floats has unpadded runs; a padded run at the end of the
  // mesh may start in the previous tile, on zero codes).
  static constexpr uint32_t kRunBlockFloats = 8;
  struct Run {
    uint32_t first_float, float_count, code_offset;
    float scale;      // metres per code unit, > 0
    uint32_t target;  // the target whose weight scales it
  };
  std::vector<uint32_t> tile_run_offsets;  // #tiles + 1 into runs (int16 codes in run_codes)
  std::vector<Run> runs;
  std::vector<int16_t> run_codes;
  // The int8 runs (code_offset into run_codes8) and the float runs (code_offset into float_run_deltas,
  // scale 1), tile by tile the same way.
  std::vector<uint32_t> tile_run8_offsets;
  std::vector<Run> runs8;
  std::vector<int8_t> run_codes8;
  std::vector<uint32_t> tile_float_run_offsets;
  std::vector<Run> float_runs;
  std::vector<float> float_run_deltas;  // metres
  // #tiles + 1 into the node's corrective vertices: those of tile i.
  std::vector<uint32_t> tile_corrective_offsets;
  std::vector<float> target_max_error_m;  // #T: the quantization bound above, metres
  // #T: a weight with |w| below this is skipped (|w| x the target's largest |component| is then under
  // target_max_error_m); 0 for a target that moves nothing.
  std::vector<float> target_negligible_weight;
  std::vector<float> neutral_normals;    // #V x 3, unit, area-weighted normals of the neutral mesh
  // Normals that can change: the corners of the triangles with a corner some target or the
  // corrective moves (every other vertex keeps its neutral normal).
  std::vector<uint32_t> normal_vertices;     // #N increasing vertex indices
  std::vector<uint32_t> normal_vertex_runs;  // (first vertex, count) pairs: normal_vertices in runs
  // The normal vertices with a triangle that never moves (on the border of what moves), increasing, and
  // the summed (2 x area) normals of those triangles; every other normal vertex's static sum is zero.
  std::vector<uint32_t> normal_static_vertices;  // #S
  std::vector<float> normal_static_sums;         // #S x 3
  std::vector<uint32_t> neutral_normal_runs; // (first vertex, count) pairs: the vertices not in
                                             // normal_vertices, which keep their neutral normal
  // The moving triangles, in mesh order: consecutive ones that share an edge (the two halves of a quad,
  // mostly) as one quad (a, b, c, d) = triangles (a, b, c) and (a, c, d), each a rotation of the mesh's
  // corners (same winding); the rest as triangles.
  std::vector<uint32_t> moving_quads;        // #Q x 4 vertex indices
  std::vector<uint32_t> moving_triangles;    // (#D - 2 #Q) x 3 vertex indices
  size_t moving_triangle_count() const { return moving_quads.size() / 2 + moving_triangles.size() / 3; }  // #D
  bool moving_triangles_use_last_vertex = false;  // a corner of either is vertex #V - 1
};

// The layout Clip::create derived for `node` (defined in clip.cpp).
const NodeLayout& node_layout(const ClipNode& node);

}  // namespace oris::runtime
