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

// What Clip::create derives once per node for the CPU jobs (quantized target runs, the normals that
// can change): private to the runtime (runtime/src/node_layout.h, not installed).
struct NodeLayout;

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
  // Index of the target called `name`, or -1.
  int find_target(const std::string& name) const;

 private:
  friend class Clip;
  friend const NodeLayout& node_layout(const ClipNode& node);
  NodeData data_;
  std::shared_ptr<const NodeLayout> layout_;  // never null in a node of a Clip
};

class Clip {
 public:
  // Validates `data` (every constraint stated on ClipData and its parts) and derives each node's layout.
  // Returns null and sets *error (when not null) to what is wrong, naming the node and field, on bad
  // data, e.g. "nodes[1] (creature): targets.vertices[812]: 9000 >= vertex count 8024" or
  // "nodes[0] (actor): correctives.stream: 240 frames, expected frame_count 300".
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

}  // namespace oris::runtime
