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
    validate_codec(*clip.correctives, frames);
  }
  if (clip.portable) validate_portable(*clip.portable, clip.mesh.positions.size(), frames);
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
  const size_t portable_targets = clip.portable ? clip.portable->target_deltas.size() : 0;
  const size_t corrective_bytes = !clip.correctives ? 0
                                  : clip.correctives->deltas.size() * 4 + clip.correctives->stream.size() +
                                        clip.correctives->vertices.size() * 4;
  builder.reserve(v * 12 * (2 + t + portable_targets) + clip.mesh.indices.size() * 4 + frames * 4 +
                  frames * (t + portable_targets) * 4 + corrective_bytes +
                  64 * (t + portable_targets + 8));  // one allocation, no regrowth

  json accessors = json::array();
  json mesh;
  std::vector<std::string> portable_names;
  std::vector<ExtraTarget> extra_targets;
  for (size_t k = 0; k < portable_targets; ++k) portable_names.push_back(portable_target_name(k));
  for (size_t k = 0; k < portable_targets; ++k)
    extra_targets.push_back({&portable_names[k], &clip.portable->target_deltas[k]});
  try {
    mesh = append_rig_mesh(clip.mesh, {}, builder, accessors, extra_targets);
  } catch (const GltfError& e) {
    throw GltfError("clip", "mesh." + e.field(), e.expected());
  }
  mesh["name"] = clip.node_name;
  mesh["extras"]["oris_unit_m"] = 1;

  // The weights animation: per frame the shapes' weights, then the portable targets'.
  std::vector<float> weights;
  const std::vector<float>* output = &clip.weights;
  if (clip.portable) {
    weights.reserve(frames * (t + portable_targets));
    for (size_t f = 0; f < frames; ++f) {
      weights.insert(weights.end(), clip.weights.begin() + long(f * t), clip.weights.begin() + long((f + 1) * t));
      const auto portable = clip.portable->weights.begin() + long(f * portable_targets);
      weights.insert(weights.end(), portable, portable + long(portable_targets));
    }
    output = &weights;
  }
  json input = scalar_accessor(builder.add_view(times.data(), times.size() * 4, 0), kFloat, frames);
  input["min"] = {times.front()};
  input["max"] = {times.back()};
  const size_t input_index = accessors.size();
  accessors.push_back(std::move(input));
  const size_t output_index = accessors.size();
  accessors.push_back(
      scalar_accessor(builder.add_view(output->data(), output->size() * 4, 0), kFloat, output->size()));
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
    node["extensions"][kCorrectiveExtension] = std::move(extension);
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
  if (clip.portable)
    document["extras"]["oris_clip"]["portable_correctives"] = {
        {"first_target", t}, {"targets", portable_targets}, {"max_error_mm", clip.portable->max_error_mm}};
  if (clip.correctives) document["extensionsUsed"] = json::array({kCorrectiveExtension});
  return assemble_glb(std::move(document), builder, "clip");
}

}  // namespace oris::gltf
