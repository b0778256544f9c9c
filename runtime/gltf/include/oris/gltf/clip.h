// The performance clip: one .glb holding one or more animated mesh nodes ("actor", and "creature" once
// `oris retarget` has run), each with its blendshapes as morph targets, its solved weights in the one
// glTF animation "performance", and its per-frame correctives (the layout below; the nodes after the
// first come from `oris retarget`). Every node shares the clip's timing (fps, frames).
//
// Layout written by encode_clip_glb, for node k (k = 0 the actor, then Clip::more_nodes in order):
//   - nodes[k] named node_name with mesh meshes[k] of the same name: the neutral POSITION, NORMAL and
//     indices, one float POSITION morph target per rig shape, mesh.extras.targetNames,
//     mesh.extras.oris_unit_m = 1; every node is in scenes[0];
//   - animation "performance": channel k, path "weights" on node k, with sampler k (LINEAR); every
//     sampler shares one input accessor of times (start_frame + i - time_origin_frame) / fps seconds;
//     sampler k's output is frame_count x #targets(k) floats;
//   - the portable correctives (when present): 1 + P more float POSITION morph targets after the rig's
//     shapes, named "oris_corrective_offset", "oris_corrective_000", ...; their weights follow the
//     shapes' in the same sampler output (the offset's is always 1, the others in [0, 1]), so any glTF
//     viewer plays the corrected performance; described by {"first_target": #shapes, "targets": 1 + P,
//     "max_error_mm"} in extras.oris_clip.portable_correctives for nodes[0] (where one-node clips
//     have always had it) and in meshes[k].extras.oris_portable_correctives for k >= 1;
//   - the exact correctives in the vendor extension ORIS_corrective_deltas on the node (listed in
//     extensionsUsed, never in extensionsRequired): {"version": 1, "codec": "raw" | "pca_residual",
//     "vertices": accessor (uint32 SCALAR, increasing), and for "raw" "deltas": accessor (float VEC3,
//     frame_count x #vertices, frame-major), for "pca_residual" "stream": bufferView (the bytes of
//     sdk/include/oris/corrective_stream.h), "tolerance_mm", "max_error_mm"};
//   - root extras.oris_clip: {"version", "fps", "time_origin_frame", "start_frame", "frame_count",
//     "unit_m": 1, "provenance": <provenance_json>, "portable_correctives"?}.
// A one-node clip is byte for byte what the writer wrote before clips had more nodes.
// Everything is in metres. Standard library only in this header.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "oris/corrective_stream.h"
#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf {

// Per-frame corrective deltas on a fixed set of vertices: codec "raw" (float32 deltas) or
// "pca_residual" (the exact stream, sdk/include/oris/corrective_stream.h).
struct ClipCorrectives {
  std::vector<uint32_t> vertices;  // #C vertex indices the corrective may move, strictly increasing, < #V
  std::string codec = "raw";       // "raw" | "pca_residual"
  std::vector<float> deltas;       // raw: frame_count x #C x 3, metres, frame-major; else empty
  std::string stream;              // pca_residual: the stream's bytes (frame_count frames, #C vertices)
  double tolerance_mm = 0;         // pca_residual: the max per-vertex error it was encoded to
  double max_error_mm = 0;         // pca_residual: the max error measured at encode time
};

// The corrective as plain morph targets, for viewers that know no extension (corrective_encoder.h).
struct ClipPortableCorrectives {
  std::vector<std::vector<float>> target_deltas;  // 1 + P of #V x 3 floats, metres; [0] the offset
  std::vector<float> weights;                     // frame_count x (1 + P), frame-major, in [0, 1]; [., 0] = 1
  double max_error_mm = 0;                        // measured at encode time against the solve
  size_t file_bytes = 0;  // read_clip: the bytes its targets' bufferViews take in the file (else unused)
};

// One animated mesh node of a clip: its mesh, its weights over the clip's frames, its correctives.
struct ClipNode {
  std::string node_name = "actor";  // unique in the clip, non-empty
  GltfMesh mesh;                    // positions and target deltas in metres; mesh.unit_m is written as 1
  std::vector<float> weights;       // frame_count x #targets, frame-major
  std::optional<ClipCorrectives> correctives;
  std::optional<ClipPortableCorrectives> portable;  // written after the rig's targets (see the layout)
};

// The clip: its first node's fields (the actor: code that knows one node reads clip.mesh, clip.weights),
// the timing every node shares, and the further nodes.
struct Clip : ClipNode {
  double fps = 30.0;                // samples per second, > 0
  int time_origin_frame = 0;        // the capture's first frame number: time 0
  int start_frame = 0;              // capture frame number of sample 0 (a chunk starts later)
  int frame_count = 0;              // samples, >= 1
  std::string provenance_json = "{}";  // a JSON object: rig, capture, solve options (kept verbatim)
  std::vector<ClipNode> more_nodes;    // nodes 1.. in file order ("creature"), same frames as node 0

  size_t node_count() const { return 1 + more_nodes.size(); }
  const ClipNode& node(size_t i) const { return i == 0 ? static_cast<const ClipNode&>(*this) : more_nodes.at(i - 1); }
  ClipNode& node(size_t i) { return i == 0 ? static_cast<ClipNode&>(*this) : more_nodes.at(i - 1); }
  // Index of the node called `name` (0 = this node's own fields), or -1.
  int find_node(const std::string& name) const {
    for (size_t i = 0; i < node_count(); ++i)
      if (node(i).node_name == name) return static_cast<int>(i);
    return -1;
  }
};

// The clip as .glb bytes. Throws GltfError (file "clip") when it is inconsistent: sizes, fps <= 0,
// frame_count < 1, corrective vertices not increasing or >= #V, a non-finite value, provenance_json not
// a JSON object, no morph target, start_frame < time_origin_frame (glTF animation times are >= 0), an
// empty or repeated node name. Mesh errors name the field "mesh.<field>" ("mesh.indices",
// "mesh.target_deltas[3]"); the fields of node k >= 1 start "nodes[k]." ("nodes[1].weights").
std::string encode_clip_glb(const Clip& clip);

// Reads a clip written by encode_clip_glb (or by another tool keeping that layout). With `node_name`:
// that node alone (more_nodes empty). Empty: every node with a mesh whose weights the animation
// "performance" drives, the first being the node carrying ORIS_corrective_deltas (else the first
// driven node) and more_nodes the others in file order; names and meshes must be unique. Every count, accessor and
// byte range is checked against what the file holds; a malformed or hostile file throws GltfError naming the
// file and field. The weights, times and corrective accessors must be dense (a bufferView, not sparse) and
// FLOAT (the vertices: any unsigned integer type); the sampler may be LINEAR or STEP; each time must agree
// with (start_frame + i - time_origin_frame) / fps of extras.oris_clip to 1/1000 frame. A "pca_residual"
// stream is fully validated (CorrectiveStream::parse) and must match frame_count and #vertices. The portable
// targets, when extras say so, are split off mesh.target_* into `portable`. mesh.normals is left empty (as
// read_gltf_mesh does).
Clip read_clip(const std::string& path, const std::string& node_name = "");
Clip read_clip_from_memory(const std::string& bytes, const std::string& path_for_errors,
                           const std::string& node_name = "");

// Sample i's exact corrective deltas (#C x 3 floats, metres) whatever the codec: "raw" copies them,
// "pca_residual" decodes the stream (parsed once, here). Keeps a reference to `clip.correctives`: the
// clip must outlive the decoder. Throws GltfError (file "clip", field "correctives...") when the clip
// has no correctives or they disagree with it (an unknown codec, sizes, a stream that does not parse).
class ClipCorrectiveDecoder {
 public:
  explicit ClipCorrectiveDecoder(const Clip& clip);  // the first node's
  ClipCorrectiveDecoder(const ClipNode& node, int frame_count);
  int frame_count() const { return frame_count_; }
  size_t vertex_count() const { return correctives_->vertices.size(); }  // #C
  // Writes sample `sample`'s #C x 3 deltas to out[0 .. 3 #C); sample in [0, frame_count).
  void decode(int sample, float* out) const;
  std::vector<float> decode(int sample) const;
  // The parsed stream (rank, residual bytes, ...) for "pca_residual"; nullptr for "raw".
  const oris::CorrectiveStream* stream() const { return stream_.empty() ? nullptr : &stream_; }

 private:
  const ClipCorrectives* correctives_;
  int frame_count_;
  oris::CorrectiveStream stream_;  // pca_residual only
};

// Sample i's portable corrective (#V x 3 floats, metres): sum over the 1 + P portable targets of
// weight[i][k] x target_k, accumulated in float in target order (what a glTF viewer computes).
// Throws GltfError (file "clip", field "portable...") when sample is out of range or sizes disagree.
std::vector<float> evaluate_portable_correctives(const ClipPortableCorrectives& portable, int sample);

}  // namespace oris::gltf
