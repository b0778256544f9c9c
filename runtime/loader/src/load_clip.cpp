// load_clip: oris_gltf's checked clip reader -> runtime::ClipData -> runtime::Clip::create.
//
// read_clip reads every node the animation "performance" drives (the actor first, then "creature" when
// `oris retarget` wrote one); node_data() converts each gltf::ClipNode into one runtime node, in that
// order, all sharing the clip's timing.
//
// The weight track: read_clip returns one weight row per sample (LINEAR or STEP samplers, times checked
// against the clip's sample times) and does not say which interpolation the sampler had, so the track
// is LINEAR with key i at sample i's time. On whole frames STEP and LINEAR agree; between frames a STEP
// clip plays interpolated.
#include "oris/loader/load_clip.h"

#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "oris/gltf/clip.h"
#include "oris/gltf/gltf_mesh.h"

namespace oris::loader {
namespace {

using oris::gltf::GltfError;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GltfError(path, "", "a readable clip .glb (the file cannot be opened)");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw GltfError(path, "", "a readable clip .glb (reading failed)");
  return std::move(bytes).str();
}

// One sample's time: (start_frame + i - time_origin_frame) / fps seconds (runtime/clip.h).
float sample_time(const oris::gltf::Clip& clip, int sample) {
  return float(double(clip.start_frame + sample - clip.time_origin_frame) / clip.fps);
}

oris::runtime::NodeCorrectives node_correctives(const oris::gltf::ClipCorrectives& c, const std::string& path,
                                                const std::string& node) {
  oris::runtime::NodeCorrectives out;
  out.vertices = c.vertices;
  const std::string field = "nodes[" + node + "].extensions.ORIS_corrective_deltas";
  if (c.codec == oris::gltf::CorrectiveCodec::kRaw) {
    out.raw = c.deltas;
  } else {
    std::string error;
    if (!out.stream.parse(reinterpret_cast<const uint8_t*>(c.stream.data()), c.stream.size(), &error))
      throw GltfError(path, field + ".stream", "a valid pca_residual stream (" + error + ")");
  }
  return out;
}

oris::runtime::NodeData node_data(oris::gltf::ClipNode&& clip, const oris::gltf::Clip& timing,
                                  const std::string& path) {
  oris::runtime::NodeData node;
  node.name = clip.node_name;
  node.positions = std::move(clip.mesh.positions);
  node.triangles = std::move(clip.mesh.indices);
  // The rig's shapes only: read_clip has split the portable corrective targets off into clip.portable.
  node.targets = oris::runtime::sparse_morph_targets(std::move(clip.mesh.target_names), clip.mesh.target_deltas);
  clip.mesh.target_deltas.clear();
  node.weights.interpolation = oris::runtime::Interpolation::kLinear;  // see the top of this file
  node.weights.times.reserve(size_t(timing.frame_count > 0 ? timing.frame_count : 0));
  for (int i = 0; i < timing.frame_count; ++i) node.weights.times.push_back(sample_time(timing, i));
  node.weights.values = std::move(clip.weights);
  if (clip.correctives) node.correctives = node_correctives(*clip.correctives, path, node.name);
  return node;
}

oris::runtime::ClipData clip_data(const std::string& bytes, const std::string& path) {
  oris::gltf::Clip clip = oris::gltf::read_clip_from_memory(bytes, path);
  oris::runtime::ClipData data;
  data.fps = clip.fps;
  data.time_origin_frame = clip.time_origin_frame;
  data.start_frame = clip.start_frame;
  data.frame_count = clip.frame_count;
  // One runtime node per driven mesh node, in read_clip's order (the actor first).
  data.nodes.reserve(clip.node_count());
  data.nodes.push_back(node_data(std::move(static_cast<oris::gltf::ClipNode&>(clip)), clip, path));
  for (oris::gltf::ClipNode& node : clip.more_nodes) data.nodes.push_back(node_data(std::move(node), clip, path));
  return data;
}

}  // namespace

std::shared_ptr<const oris::runtime::Clip> load_clip_from_memory(const std::string& bytes,
                                                                 const std::string& path_for_errors) {
  std::string error;
  std::shared_ptr<const oris::runtime::Clip> clip =
      oris::runtime::Clip::create(clip_data(bytes, path_for_errors), &error);
  if (!clip) throw GltfError(path_for_errors, "", "a clip the runtime accepts (" + error + ")");
  return clip;
}

std::shared_ptr<const oris::runtime::Clip> load_clip(const std::string& path) {
  return load_clip_from_memory(read_bytes(path), path);
}

}  // namespace oris::loader
