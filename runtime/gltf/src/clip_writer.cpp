// encode_clip_glb: the performance clip as one .glb (layout in clip.h): the rig mesh of glb_writer, a
// "performance" weights animation, and the raw per-frame correctives in ORIS_corrective_deltas.
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "glb_builder.h"
#include "oris/gltf/clip.h"

namespace oris::gltf {

namespace {

using namespace internal;

constexpr int kUnsignedInt = 5125, kFloat = 5126;
constexpr const char* kCorrectiveExtension = "ORIS_corrective_deltas";

[[noreturn]] void fail(const std::string& field, const std::string& expected) {
  throw GltfError("clip", field, expected);
}

bool all_finite(const std::vector<float>& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// The clip's own fields (the mesh is checked by append_rig_mesh). Returns the parsed provenance.
json validate(const Clip& clip) {
  if (clip.node_name.empty()) fail("node_name", "a node name");
  if (!(std::isfinite(clip.fps) && clip.fps > 0)) fail("fps", "a positive number of samples per second");
  if (clip.frame_count < 1) fail("frame_count", "at least 1 sample, found " + std::to_string(clip.frame_count));
  if (clip.start_frame < clip.time_origin_frame)
    fail("start_frame", "a frame at or after time_origin_frame " + std::to_string(clip.time_origin_frame) +
                            " (glTF animation times are >= 0), found " + std::to_string(clip.start_frame));
  if (int64_t{clip.start_frame} + clip.frame_count - 1 > std::numeric_limits<int>::max())
    fail("frame_count", "a last frame that fits in an int");
  const size_t targets = clip.mesh.target_count();
  if (targets == 0) fail("mesh.target_deltas", "at least one morph target for the weights animation");
  const size_t frames = static_cast<size_t>(clip.frame_count);
  if (clip.weights.size() != frames * targets)
    fail("weights", std::to_string(frames * targets) + " values (frame_count x #targets), found " +
                        std::to_string(clip.weights.size()));
  if (!all_finite(clip.weights)) fail("weights", "finite values");
  if (clip.correctives) {
    const std::vector<uint32_t>& vertices = clip.correctives->vertices;
    if (vertices.empty()) fail("correctives.vertices", "at least one vertex (or no correctives)");
    for (size_t i = 0; i < vertices.size(); ++i) {
      if (vertices[i] >= clip.mesh.vertex_count())
        fail("correctives.vertices[" + std::to_string(i) + "]",
             "a vertex below the vertex count " + std::to_string(clip.mesh.vertex_count()) + ", found " +
                 std::to_string(vertices[i]));
      if (i > 0 && vertices[i] <= vertices[i - 1])
        fail("correctives.vertices[" + std::to_string(i) + "]", "strictly increasing vertex indices");
    }
    if (clip.correctives->deltas.size() != frames * vertices.size() * 3)
      fail("correctives.deltas", std::to_string(frames * vertices.size() * 3) +
                                     " values (frame_count x #vertices x 3), found " +
                                     std::to_string(clip.correctives->deltas.size()));
    if (!all_finite(clip.correctives->deltas)) fail("correctives.deltas", "finite values");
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

}  // namespace

std::string encode_clip_glb(const Clip& clip) {
  json provenance = validate(clip);
  const std::vector<float> times = sample_times(clip);

  BinaryBuilder builder;
  const size_t v = clip.mesh.vertex_count(), t = clip.mesh.target_count(), frames = times.size();
  const size_t corrective_floats = clip.correctives ? clip.correctives->deltas.size() : 0;
  const size_t corrective_vertices = clip.correctives ? clip.correctives->vertices.size() : 0;
  builder.reserve(v * 12 * (2 + t) + clip.mesh.indices.size() * 4 + frames * 4 + clip.weights.size() * 4 +
                  corrective_vertices * 4 + corrective_floats * 4 + 64 * (t + 8));  // one allocation, no regrowth

  json accessors = json::array();
  json mesh;
  try {
    mesh = append_rig_mesh(clip.mesh, {}, builder, accessors);
  } catch (const GltfError& e) {
    throw GltfError("clip", "mesh." + e.field(), e.expected());
  }
  mesh["name"] = clip.node_name;
  mesh["extras"]["oris_unit_m"] = 1;

  // The weights animation.
  json input = scalar_accessor(builder.add_view(times.data(), times.size() * 4, 0), kFloat, frames);
  input["min"] = {times.front()};
  input["max"] = {times.back()};
  const size_t input_index = accessors.size();
  accessors.push_back(std::move(input));
  const size_t output_index = accessors.size();
  accessors.push_back(
      scalar_accessor(builder.add_view(clip.weights.data(), clip.weights.size() * 4, 0), kFloat, clip.weights.size()));
  const json animation = {
      {"name", "performance"},
      {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
      {"samplers", json::array({{{"input", input_index}, {"output", output_index}, {"interpolation", "LINEAR"}}})}};

  json node = {{"name", clip.node_name}, {"mesh", 0}};
  if (clip.correctives) {
    const ClipCorrectives& c = *clip.correctives;
    const size_t vertices_index = accessors.size();
    json vertices = scalar_accessor(builder.add_view(c.vertices.data(), c.vertices.size() * 4, 0), kUnsignedInt,
                                    c.vertices.size());
    vertices["min"] = {c.vertices.front()};
    vertices["max"] = {c.vertices.back()};
    accessors.push_back(std::move(vertices));
    const size_t deltas_index = accessors.size();
    accessors.push_back({{"bufferView", builder.add_view(c.deltas.data(), c.deltas.size() * 4, 0)},
                         {"componentType", kFloat},
                         {"count", c.deltas.size() / 3},
                         {"type", "VEC3"}});
    node["extensions"][kCorrectiveExtension] = {
        {"version", 1}, {"codec", "raw"}, {"vertices", vertices_index}, {"deltas", deltas_index}};
  }

  json document = {
      {"asset", {{"version", "2.0"}, {"generator", "oris"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({std::move(node)})},
      {"meshes", json::array({std::move(mesh)})},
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
  if (clip.correctives) document["extensionsUsed"] = json::array({kCorrectiveExtension});
  return assemble_glb(std::move(document), builder, "clip");
}

}  // namespace oris::gltf
