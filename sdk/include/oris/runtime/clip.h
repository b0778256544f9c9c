// The runtime's clip: immutable playback data (Clip::create validates it) shared by any number of
// players on any threads (std::shared_ptr<const Clip>). Each node ("actor", "creature") is a triangle
// mesh with its rig's blendshapes as sparse morph targets, the glTF 2.0 weight track that drives them and,
// optionally, exact per-frame correctives on a fixed vertex set (the clip .glb's portable corrective
// targets are not part of a node: the exact correctives replace them). Time: sample i is at
// (start_frame + i - time_origin_frame) / fps seconds, capture frame start_frame + i; the weight track keeps
// its own key times. Units: metres, seconds. Errors: create() returns null and names the node and field.
// C++17, standard library only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "oris/corrective_stream.h"

namespace oris::runtime {

// glTF 2.0 animation sampler interpolation.
enum class Interpolation { kStep, kLinear, kCubicSpline };
const char* interpolation_name(Interpolation interpolation);  // "STEP", "LINEAR", "CUBICSPLINE"

// A glTF 2.0 sampler on a node's "weights" path, #K keys of #T weights.
struct WeightTrack {
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;   // #K >= 1 key times, seconds, finite, strictly increasing
  // STEP, LINEAR: #K x #T (key-major). CUBICSPLINE: #K x 3 x #T: per key the #T in-tangents a_k, the
  // #T values v_k, the #T out-tangents b_k (the glTF layout). Finite.
  std::vector<float> values;
};

// The rig's blendshapes as sparse morph targets, compressed sparse rows: target k moves the vertices
// vertices[offsets[k] .. offsets[k+1]) by the matching rows of deltas.
struct MorphTargets {
  std::vector<std::string> names;  // #T, non-empty, unique
  std::vector<uint32_t> offsets;   // #T + 1, offsets[0] = 0, non-decreasing, offsets[#T] = #E
  std::vector<uint32_t> vertices;  // #E vertex indices, strictly increasing within a target, < #V
  std::vector<float> deltas;       // #E x 3 position deltas, metres, finite

  size_t count() const { return names.size(); }
};

// Dense per-target deltas (#T of #V x 3 floats) as MorphTargets, keeping the vertices whose delta is
// not exactly (0, 0, 0). Sizes are not checked here (Clip::create does).
MorphTargets sparse_morph_targets(std::vector<std::string> names, const std::vector<std::vector<float>>& dense);

// The exact per-frame correctives of one node: the stream (codec "pca_residual") or raw floats.
struct NodeCorrectives {
  std::vector<uint32_t> vertices;  // #C, strictly increasing, < #V; empty: the node has no correctives
  oris::CorrectiveStream stream;   // frame_count frames of #C vertices, or empty when `raw` is used
  std::vector<float> raw;          // frame_count x #C x 3, metres, frame-major (codec "raw"), or empty

  bool present() const { return !vertices.empty(); }
};

struct NodeData {
  std::string name;                 // "actor", "creature", ...; unique in the clip
  std::vector<float> positions;     // #V x 3 neutral positions, metres, finite, #V >= 1
  std::vector<uint32_t> triangles;  // #F x 3 vertex indices, counter-clockwise, < #V
  MorphTargets targets;             // the rig's shapes only
  WeightTrack weights;              // #T weights per key, in targets.names order
  NodeCorrectives correctives;
};

struct ClipData {
  double fps = 30.0;          // samples per second, finite, > 0
  int time_origin_frame = 0;  // capture frame number at time 0
  int start_frame = 0;        // capture frame number of sample 0, >= time_origin_frame
  int frame_count = 0;        // samples, >= 1
  std::vector<NodeData> nodes;
};

// What a clip derives once per node for the jobs (evaluate_positions_job.h, evaluate_normals_job.h).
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
  // most kLeftOutBudgetM (1 um), so a vertex is within max |w| x 1 um of the dense sum, plus the
  // per-target bounds above.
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

class ClipNode {
 public:
  const std::string& name() const { return data_.name; }
  size_t vertex_count() const { return data_.positions.size() / 3; }
  size_t triangle_count() const { return data_.triangles.size() / 3; }
  size_t target_count() const { return data_.targets.count(); }
  const std::vector<float>& positions() const { return data_.positions; }
  const std::vector<uint32_t>& triangles() const { return data_.triangles; }
  const MorphTargets& targets() const { return data_.targets; }
  const WeightTrack& weights() const { return data_.weights; }
  const NodeCorrectives& correctives() const { return data_.correctives; }
  size_t corrective_vertex_count() const { return data_.correctives.vertices.size(); }  // #C
  const NodeLayout& layout() const { return layout_; }
  // Index of the target called `name`, or -1.
  int find_target(const std::string& name) const;

 private:
  friend class Clip;
  NodeData data_;
  NodeLayout layout_;
};

class Clip {
 public:
  // Validates `data` (validate_clip_data) and derives each node's layout. Returns null and sets
  // *error (when not null) to what is wrong, naming the node and field, on bad data.
  static std::shared_ptr<const Clip> create(ClipData data, std::string* error);

  double fps() const { return fps_; }
  int time_origin_frame() const { return time_origin_frame_; }
  int start_frame() const { return start_frame_; }
  int frame_count() const { return frame_count_; }
  int last_frame() const { return start_frame_ + frame_count_ - 1; }  // capture frame of the last sample
  double start_time() const { return (start_frame_ - time_origin_frame_) / fps_; }  // seconds
  double end_time() const { return (last_frame() - time_origin_frame_) / fps_; }    // seconds

  // The (fractional) sample position at `time_s`, clamped to [0, frame_count - 1].
  double sample_at(double time_s) const;
  // The (fractional) capture frame at `time_s`, clamped to [start_frame, last_frame()].
  double frame_at(double time_s) const { return start_frame_ + sample_at(time_s); }

  size_t node_count() const { return nodes_.size(); }
  const ClipNode& node(size_t i) const { return nodes_[i]; }
  int find_node(const std::string& name) const;  // index, or -1
  std::vector<std::string> node_names() const;

 private:
  Clip() = default;
  double fps_ = 30.0;
  int time_origin_frame_ = 0, start_frame_ = 0, frame_count_ = 0;
  std::vector<ClipNode> nodes_;
};

// The checks of Clip::create: "" when `data` is valid, else what is wrong, e.g.
// "nodes[1] (creature): targets.vertices[812]: 9000 >= vertex count 8024" or
// "nodes[0] (actor): correctives.stream: 240 frames, expected frame_count 300".
std::string validate_clip_data(const ClipData& data);

}  // namespace oris::runtime
