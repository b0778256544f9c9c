// encode_clip_glb: the performance clip as one .glb (layout in clip.h): the rig mesh of glb_writer with
// the portable corrective targets after the rig's shapes, a "performance" weights animation, and the
// exact per-frame correctives (raw floats or the pca_residual stream) in ORIS_corrective_deltas.
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "clip_layout.h"
#include "glb_builder.h"
#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"

namespace oris::gltf {

namespace {

using namespace internal;

constexpr int kUnsignedInt = 5125, kFloat = 5126;

[[noreturn]] void fail(const std::string& field, const std::string& expected) {
  throw GltfError("clip", field, expected);
}

bool all_finite(const std::vector<float>& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// The exact correctives' payload for their codec (the vertices are checked by the caller).
void validate_codec(const ClipCorrectives& c, size_t frames) {
  const size_t count = c.vertices.size();
  if (c.codec == kRawCodec) {
    if (c.deltas.size() != frames * count * 3)
      fail("correctives.deltas", std::to_string(frames * count * 3) + " values (frame_count x #vertices x 3), found " +
                                     std::to_string(c.deltas.size()));
    if (!all_finite(c.deltas)) fail("correctives.deltas", "finite values");
    if (!c.stream.empty()) fail("correctives.stream", "no stream with codec \"raw\" (the deltas hold the values)");
    return;
  }
  if (c.codec != kPcaResidualCodec)
    fail("correctives.codec", "\"raw\" or \"pca_residual\", found \"" + c.codec + "\"");
  if (!c.deltas.empty())
    fail("correctives.deltas", "no deltas with codec \"pca_residual\" (the stream holds them)");
  oris::CorrectiveStream stream;
  std::string error;
  if (!stream.parse(reinterpret_cast<const uint8_t*>(c.stream.data()), c.stream.size(), &error))
    fail("correctives.stream", "a valid corrective stream (" + error + ")");
  if (size_t(stream.frame_count()) != frames)
    fail("correctives.stream", "frame_count " + std::to_string(frames) + " (the clip's), found " +
                                   std::to_string(stream.frame_count()));
  if (size_t(stream.vertex_count()) != count)
    fail("correctives.stream", "vertex_count " + std::to_string(count) + " (#correctives.vertices), found " +
                                   std::to_string(stream.vertex_count()));
  if (!(std::isfinite(c.tolerance_mm) && c.tolerance_mm > 0))
    fail("correctives.tolerance_mm", "a positive number of millimetres");
  if (!(std::isfinite(c.max_error_mm) && c.max_error_mm >= 0))
    fail("correctives.max_error_mm", "a non-negative number of millimetres");
}

// The portable targets: 1 + P of #V x 3, and frame_count x (1 + P) weights in [0, 1] with column 0 at 1.
void validate_portable(const ClipPortableCorrectives& p, size_t position_floats, size_t frames) {
  if (p.target_deltas.empty()) fail("portable.target_deltas", "1 + P targets (the offset first)");
  for (size_t k = 0; k < p.target_deltas.size(); ++k) {
    const std::string field = "portable.target_deltas[" + std::to_string(k) + "]";
    if (p.target_deltas[k].size() != position_floats)
      fail(field, std::to_string(position_floats) + " values (#V x 3), found " +
                      std::to_string(p.target_deltas[k].size()));
    if (!all_finite(p.target_deltas[k])) fail(field, "finite values");
  }
  const size_t columns = p.target_deltas.size();
  if (p.weights.size() != frames * columns)
    fail("portable.weights", std::to_string(frames * columns) + " values (frame_count x (1 + P)), found " +
                                 std::to_string(p.weights.size()));
  for (size_t i = 0; i < p.weights.size(); ++i) {
    const float w = p.weights[i];
    const std::string field = "portable.weights[" + std::to_string(i) + "]";
    if (i % columns == 0 && w != 1.0f)
      fail(field, "1 (the offset target's weight, frame " + std::to_string(i / columns) + ")");
    if (!(w >= -kPortableWeightSlack && w <= 1.0f + kPortableWeightSlack)) fail(field, "a weight in [0, 1]");
  }
  if (!(std::isfinite(p.max_error_mm) && p.max_error_mm >= 0))
    fail("portable.max_error_mm", "a non-negative number of millimetres");
}

// One node's fields (its mesh is checked by append_rig_mesh); `prefix` starts its field names ("" for
// node 0, "nodes[1]." for the next).
void validate_node(const ClipNode& node, size_t frames, const std::string& prefix) {
  if (node.node_name.empty()) fail(prefix + "node_name", "a node name");
  const size_t targets = node.mesh.target_count();
  if (targets == 0) fail(prefix + "mesh.target_deltas", "at least one morph target for the weights animation");
  if (node.weights.size() != frames * targets)
    fail(prefix + "weights", std::to_string(frames * targets) + " values (frame_count x #targets), found " +
                                 std::to_string(node.weights.size()));
  if (!all_finite(node.weights)) fail(prefix + "weights", "finite values");
  if (node.correctives) {
    const std::vector<uint32_t>& vertices = node.correctives->vertices;
    if (vertices.empty()) fail(prefix + "correctives.vertices", "at least one vertex (or no correctives)");
    for (size_t i = 0; i < vertices.size(); ++i) {
      if (vertices[i] >= node.mesh.vertex_count())
        fail(prefix + "correctives.vertices[" + std::to_string(i) + "]",
             "a vertex below the vertex count " + std::to_string(node.mesh.vertex_count()) + ", found " +
                 std::to_string(vertices[i]));
      if (i > 0 && vertices[i] <= vertices[i - 1])
        fail(prefix + "correctives.vertices[" + std::to_string(i) + "]", "strictly increasing vertex indices");
    }
    try {
      validate_codec(*node.correctives, frames);
    } catch (const GltfError& e) {
      throw GltfError("clip", prefix + e.field(), e.expected());
    }
  }
  if (node.portable) {
    try {
      validate_portable(*node.portable, node.mesh.positions.size(), frames);
    } catch (const GltfError& e) {
      throw GltfError("clip", prefix + e.field(), e.expected());
    }
  }
}

std::string node_prefix(size_t k) { return k == 0 ? "" : "nodes[" + std::to_string(k) + "]."; }

// The clip's own fields and every node's. Returns the parsed provenance.
json validate(const Clip& clip) {
  if (!(std::isfinite(clip.fps) && clip.fps > 0)) fail("fps", "a positive number of samples per second");
  if (clip.frame_count < 1) fail("frame_count", "at least 1 sample, found " + std::to_string(clip.frame_count));
  if (clip.start_frame < clip.time_origin_frame)
    fail("start_frame", "a frame at or after time_origin_frame " + std::to_string(clip.time_origin_frame) +
                            " (glTF animation times are >= 0), found " + std::to_string(clip.start_frame));
  if (int64_t{clip.start_frame} + clip.frame_count - 1 > std::numeric_limits<int>::max())
    fail("frame_count", "a last frame that fits in an int");
  const size_t frames = static_cast<size_t>(clip.frame_count);
  for (size_t k = 0; k < clip.node_count(); ++k) {
    validate_node(clip.node(k), frames, node_prefix(k));
    for (size_t j = 0; j < k; ++j)
      if (clip.node(j).node_name == clip.node(k).node_name)
        fail(node_prefix(k) + "node_name", "a name no other node has, found \"" + clip.node(k).node_name +
                                               "\" twice");
  }
  json provenance = json::parse(clip.provenance_json, nullptr, /*allow_exceptions=*/false);
  if (provenance.is_discarded() || !provenance.is_object()) fail("provenance_json", "a JSON object");
  return provenance;
}

// Sample times in seconds: (start_frame + i - time_origin_frame) / fps, strictly increasing as floats.
std::vector<float> sample_times(const Clip& clip) {
  std::vector<float> times(static_cast<size_t>(clip.frame_count));
  for (size_t i = 0; i < times.size(); ++i) {
    const double frame = double(clip.start_frame) + double(i) - double(clip.time_origin_frame);
    times[i] = static_cast<float>(frame / clip.fps);
    if (!std::isfinite(times[i]) || (i > 0 && times[i] <= times[i - 1]))
      fail("fps", "sample times that stay distinct as 32-bit floats (frame " +
                      std::to_string(int64_t{clip.start_frame} + int64_t(i)) + ")");
  }
  return times;
}

json scalar_accessor(size_t view, int component_type, size_t count) {
  return {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", "SCALAR"}};
}


// A node's portable targets as the layout describes them.
json portable_info(const ClipNode& node) {
  return {{"first_target", node.mesh.target_count()},
          {"targets", node.portable->target_deltas.size()},
          {"max_error_mm", node.portable->max_error_mm}};
}

// The bytes node k will take in the BIN chunk, for one allocation.
size_t node_bytes(const ClipNode& node, size_t frames) {
  const size_t v = node.mesh.vertex_count(), t = node.mesh.target_count();
  const size_t portable_targets = node.portable ? node.portable->target_deltas.size() : 0;
  const size_t corrective_bytes = !node.correctives ? 0
                                  : node.correctives->deltas.size() * 4 + node.correctives->stream.size() +
                                        node.correctives->vertices.size() * 4;
  return v * 12 * (2 + t + portable_targets) + node.mesh.indices.size() * 4 + frames * (t + portable_targets) * 4 +
         corrective_bytes + 64 * (t + portable_targets + 8);
}

// Appends node k's mesh as meshes[k] (the rig's targets, then the portable ones).
void append_node_mesh(const ClipNode& node, size_t k, BinaryBuilder& builder, json& accessors, json& meshes) {
  const size_t portable_targets = node.portable ? node.portable->target_deltas.size() : 0;
  std::vector<std::string> portable_names;
  std::vector<ExtraTarget> extra_targets;
  for (size_t p = 0; p < portable_targets; ++p) portable_names.push_back(portable_target_name(p));
  for (size_t p = 0; p < portable_targets; ++p)
    extra_targets.push_back({&portable_names[p], &node.portable->target_deltas[p]});
  json mesh;
  try {
    mesh = append_rig_mesh(node.mesh, {}, builder, accessors, extra_targets);
  } catch (const GltfError& e) {
    throw GltfError("clip", node_prefix(k) + "mesh." + e.field(), e.expected());
  }
  mesh["name"] = node.node_name;
  mesh["extras"]["oris_unit_m"] = 1;
  if (k > 0 && node.portable) mesh["extras"]["oris_portable_correctives"] = portable_info(node);
  meshes.push_back(std::move(mesh));
}

// Appends node k's weights output accessor (the sampler's output, returned) and its corrective
// extension; returns the glTF node.
json append_node_animation(const ClipNode& node, size_t k, size_t frames, BinaryBuilder& builder, json& accessors,
                           size_t& output_index) {
  const size_t t = node.mesh.target_count();
  const size_t portable_targets = node.portable ? node.portable->target_deltas.size() : 0;
  // The weights: per frame the shapes' weights, then the portable targets'.
  std::vector<float> weights;
  const std::vector<float>* output = &node.weights;
  if (node.portable) {
    weights.reserve(frames * (t + portable_targets));
    for (size_t f = 0; f < frames; ++f) {
      weights.insert(weights.end(), node.weights.begin() + long(f * t), node.weights.begin() + long((f + 1) * t));
      const auto portable = node.portable->weights.begin() + long(f * portable_targets);
      weights.insert(weights.end(), portable, portable + long(portable_targets));
    }
    output = &weights;
  }
  output_index = accessors.size();
  accessors.push_back(
      scalar_accessor(builder.add_view(output->data(), output->size() * 4, 0), kFloat, output->size()));

  json gltf_node = {{"name", node.node_name}, {"mesh", k}};
  if (node.correctives) {
    const ClipCorrectives& c = *node.correctives;
    const size_t vertices_index = accessors.size();
    json vertices = scalar_accessor(builder.add_view(c.vertices.data(), c.vertices.size() * 4, 0), kUnsignedInt,
                                    c.vertices.size());
    vertices["min"] = {c.vertices.front()};
    vertices["max"] = {c.vertices.back()};
    accessors.push_back(std::move(vertices));
    json extension = {{"version", 1}, {"codec", c.codec}, {"vertices", vertices_index}};
    if (c.codec == kRawCodec) {
      extension["deltas"] = accessors.size();
      accessors.push_back({{"bufferView", builder.add_view(c.deltas.data(), c.deltas.size() * 4, 0)},
                           {"componentType", kFloat},
                           {"count", c.deltas.size() / 3},
                           {"type", "VEC3"}});
    } else {  // pca_residual: the stream's bytes in their own bufferView (4-byte aligned, as every view)
      extension["stream"] = builder.add_view(c.stream.data(), c.stream.size(), 0);
      extension["tolerance_mm"] = c.tolerance_mm;
      extension["max_error_mm"] = c.max_error_mm;
    }
    gltf_node["extensions"][kCorrectiveExtension] = std::move(extension);
  }
  return gltf_node;
}

}  // namespace

std::string encode_clip_glb(const Clip& clip) {
  json provenance = validate(clip);
  const std::vector<float> times = sample_times(clip);
  const size_t frames = times.size(), node_count = clip.node_count();

  BinaryBuilder builder;
  size_t bytes = frames * 4;
  for (size_t k = 0; k < node_count; ++k) bytes += node_bytes(clip.node(k), frames);
  builder.reserve(bytes);  // one allocation, no regrowth

  // The one-node clip's order for node 0 (its mesh, the shared times, its weights, its correctives), then each
  // further node's mesh, weights and correctives.
  json accessors = json::array(), meshes = json::array(), nodes = json::array(), channels = json::array(),
       samplers = json::array(), scene_nodes = json::array();
  size_t input_index = 0;
  bool any_correctives = false;
  for (size_t k = 0; k < node_count; ++k) {
    const ClipNode& node = clip.node(k);
    append_node_mesh(node, k, builder, accessors, meshes);
    if (k == 0) {
      json input = scalar_accessor(builder.add_view(times.data(), times.size() * 4, 0), kFloat, frames);
      input["min"] = {times.front()};
      input["max"] = {times.back()};
      input_index = accessors.size();
      accessors.push_back(std::move(input));
    }
    size_t output_index = 0;
    nodes.push_back(append_node_animation(node, k, frames, builder, accessors, output_index));
    channels.push_back({{"sampler", k}, {"target", {{"node", k}, {"path", "weights"}}}});
    samplers.push_back({{"input", input_index}, {"output", output_index}, {"interpolation", "LINEAR"}});
    scene_nodes.push_back(k);
    any_correctives = any_correctives || node.correctives.has_value();
  }
  const json animation = {
      {"name", "performance"}, {"channels", std::move(channels)}, {"samplers", std::move(samplers)}};

  json document = {
      {"asset", {{"version", "2.0"}, {"generator", "oris"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", std::move(scene_nodes)}}})},
      {"nodes", std::move(nodes)},
      {"meshes", std::move(meshes)},
      {"animations", json::array({animation})},
      {"accessors", std::move(accessors)},
      {"extras",
       {{"oris_clip",
         {{"version", 1},
          {"fps", clip.fps},
          {"time_origin_frame", clip.time_origin_frame},
          {"start_frame", clip.start_frame},
          {"frame_count", clip.frame_count},
          {"unit_m", 1},
          {"provenance", std::move(provenance)}}}}},
  };
  if (clip.portable) document["extras"]["oris_clip"]["portable_correctives"] = portable_info(clip);
  if (any_correctives) document["extensionsUsed"] = json::array({kCorrectiveExtension});
  return assemble_glb(std::move(document), builder, "clip");
}

}  // namespace oris::gltf
