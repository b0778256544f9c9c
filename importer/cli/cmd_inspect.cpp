// `oris inspect CLIP.glb [--json]`: what a performance clip holds: each node ("actor", "creature") with
// its mesh, morph targets, exact correctives (codec, stream bytes and their ratio to raw float32, rank,
// residual, tolerance and measured error) and portable corrective targets; frames and fps; provenance.
// In --json the first node's facts stay at the top level (as for one-node clips) and "nodes" lists all.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "arg_parser.h"
#include "clip_file.h"
#include "commands.h"
#include "oris/gltf/clip.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

using ojson = nlohmann::ordered_json;

// The exact correctives as `oris inspect` reports them (bytes as stored in the file).
struct CorrectiveFacts {
  gltf::CorrectiveCodec codec = gltf::CorrectiveCodec::kRaw;
  size_t vertices = 0;             // #C
  double stream_bytes = 0;         // raw: the float32 deltas; pca_residual: the stream
  double raw_bytes = 0;            // frames x #C x 12: what raw float32 deltas take
  double stored_bytes = 0;         // stream_bytes + the uint32 vertex list
  int rank = -1, int16_columns = 0;  // pca_residual only
  double residual_bytes = 0;
  double tolerance_mm = 0, max_error_mm = 0;  // pca_residual: the bound and the error measured at encode
  double largest_mm = 0;           // the largest corrective displacement of any vertex in any frame
};

CorrectiveFacts corrective_facts(const std::string& path, const gltf::ClipNode& clip, int frame_count) {
  const gltf::ClipCorrectives& c = *clip.correctives;
  CorrectiveFacts f;
  f.codec = c.codec;
  f.vertices = c.vertices.size();
  f.raw_bytes = 12.0 * frame_count * static_cast<double>(f.vertices);
  f.stream_bytes = c.codec == gltf::CorrectiveCodec::kRaw ? 4.0 * static_cast<double>(c.deltas.size()) : static_cast<double>(c.stream.size());
  f.stored_bytes = f.stream_bytes + 4.0 * static_cast<double>(f.vertices);
  try {
    const gltf::ClipCorrectiveDecoder decoder(clip, frame_count);
    if (const CorrectiveStream* stream = decoder.stream()) {
      f.rank = stream->rank();
      f.int16_columns = stream->int16_columns();
      f.residual_bytes = static_cast<double>(stream->residual_bytes());
      f.tolerance_mm = c.tolerance_mm;
      f.max_error_mm = c.max_error_mm;
    }
    std::vector<float> deltas(f.vertices * 3);
    double largest = 0.0;
    for (int i = 0; i < frame_count; ++i) {
      decoder.decode(i, deltas.data());
      for (size_t j = 0; j + 2 < deltas.size(); j += 3) {
        const double x = deltas[j], y = deltas[j + 1], z = deltas[j + 2];
        largest = std::max(largest, x * x + y * y + z * z);
      }
    }
    f.largest_mm = std::sqrt(largest) * 1000.0;
  } catch (const gltf::GltfError& e) {  // read_clip checked the stream already: not expected
    throw InputError(path, clip.node_name + " ORIS_corrective_deltas", e.expected());
  }
  return f;
}

// Vertices any portable target moves.
size_t portable_vertices(const gltf::ClipPortableCorrectives& p) {
  const size_t v = p.target_deltas.empty() ? 0 : p.target_deltas[0].size() / 3;
  size_t moved = 0;
  for (size_t i = 0; i < v; ++i)
    if (std::any_of(p.target_deltas.begin(), p.target_deltas.end(), [&](const std::vector<float>& t) {
          return t[i * 3] != 0.0f || t[i * 3 + 1] != 0.0f || t[i * 3 + 2] != 0.0f;
        }))
      ++moved;
  return moved;
}

// One node's facts as JSON (the keys of a one-node clip's top level).
ojson node_json(const std::string& path, const gltf::ClipNode& node, int frame_count) {
  const gltf::GltfMesh& m = node.mesh;
  ojson correctives;  // null without correctives
  if (node.correctives) {
    const CorrectiveFacts c = corrective_facts(path, node, frame_count);
    const bool pca = c.codec == gltf::CorrectiveCodec::kPcaResidual;
    correctives = {{"codec", gltf::corrective_codec_name(c.codec)},
                   {"vertices", c.vertices},
                   {"bytes", c.stored_bytes},
                   {"bytes_per_frame", c.stored_bytes / frame_count},
                   {"stream_bytes", c.stream_bytes},
                   {"raw_float32_bytes", c.raw_bytes},
                   {"ratio_to_raw", c.stream_bytes / c.raw_bytes},
                   {"rank", pca ? ojson(c.rank) : ojson()},
                   {"int16_columns", pca ? ojson(c.int16_columns) : ojson()},
                   {"residual_bytes", pca ? ojson(c.residual_bytes) : ojson()},
                   {"tolerance_mm", pca ? ojson(c.tolerance_mm) : ojson()},
                   {"max_error_mm", pca ? ojson(c.max_error_mm) : ojson(0.0)},
                   {"largest_displacement_mm", c.largest_mm}};
  }
  ojson portable_json;  // null without portable targets
  if (const gltf::ClipPortableCorrectives* portable = node.portable ? &*node.portable : nullptr)
    portable_json = {{"targets", portable->target_deltas.size()},
                     {"vertices", portable_vertices(*portable)},
                     {"bytes", portable->file_bytes},
                     {"max_error_mm", portable->max_error_mm}};
  return {{"node", node.node_name},
          {"vertices", m.vertex_count()},
          {"triangles", m.triangle_count()},
          {"targets", m.target_names},
          {"correctives", correctives},
          {"portable_correctives", portable_json}};
}

// One node's facts as text.
void print_node(const std::string& path, const gltf::ClipNode& node, int frame_count) {
  const gltf::GltfMesh& m = node.mesh;
  const double mesh_bytes = 4.0 * static_cast<double>(m.positions.size() + m.indices.size());
  double target_values = 0.0;
  for (const auto& d : m.target_deltas) target_values += static_cast<double>(d.size());
  std::printf("  node %s: %zu vertices, %zu triangles, %zu morph targets (%.1f MB mesh, %.1f MB targets as floats), "
              "weights %.1f KB\n",
              node.node_name.c_str(), m.vertex_count(), m.triangle_count(), m.target_count(), mesh_bytes / 1e6,
              4.0 * target_values / 1e6, 4.0 * static_cast<double>(node.weights.size()) / 1e3);
  CorrectiveFacts c;
  if (node.correctives) c = corrective_facts(path, node, frame_count);
  if (node.correctives && c.codec == gltf::CorrectiveCodec::kRaw) {
    std::printf("    correctives (ORIS_corrective_deltas): codec raw, %zu vertices, %.1f MB, %.1f KB per frame, "
                "largest displacement %.3f mm\n",
                c.vertices, c.stored_bytes / 1e6, c.stored_bytes / frame_count / 1e3, c.largest_mm);
  } else if (node.correctives) {
    std::printf("    correctives (ORIS_corrective_deltas): codec %s, %zu vertices, stream %.3f MB = %.2f%% of %.1f MB "
                "raw float32 (%.1f KB per frame)\n",
                gltf::corrective_codec_name(c.codec), c.vertices, c.stream_bytes / 1e6, 100.0 * c.stream_bytes / c.raw_bytes,
                c.raw_bytes / 1e6, c.stream_bytes / frame_count / 1e3);
    std::printf("      rank %d (%d int16 columns), residual %.3f MB; tolerance %.3f mm, measured max error %.3f mm, "
                "largest displacement %.3f mm\n",
                c.rank, c.int16_columns, c.residual_bytes / 1e6, c.tolerance_mm, c.max_error_mm, c.largest_mm);
  } else {
    std::printf("    correctives: none (solved with --no-correctives)\n");
  }
  if (const gltf::ClipPortableCorrectives* portable = node.portable ? &*node.portable : nullptr)
    std::printf("    portable correctives: %zu morph targets (offset + %zu) on %zu vertices, %.3f MB stored, max "
                "error %.3f mm\n",
                portable->target_deltas.size(), portable->target_deltas.size() - 1, portable_vertices(*portable),
                static_cast<double>(portable->file_bytes) / 1e6, portable->max_error_mm);
  else if (node.correctives)
    std::printf("    portable correctives: none (viewers without ORIS_corrective_deltas play the blendshapes only)\n");
}

}  // namespace

int run_inspect(int argc, char** argv) {
  ArgParser args("oris inspect",
                 "What a performance clip holds: nodes, meshes, targets, frames, correctives, sizes.");
  args.positional("clip", "CLIP.glb, written by `oris solve`, `oris merge` or `oris retarget`");
  args.flag("json", "print it as JSON instead of text");
  if (!args.parse(argc, argv)) return 0;
  const std::string path = args.get("clip");
  const gltf::Clip clip = read_clip_file(path);
  std::error_code ec;
  const auto file_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  ojson provenance = ojson::parse(clip.provenance_json, nullptr, false);

  if (args.has("json")) {
    ojson nodes = ojson::array();
    for (size_t k = 0; k < clip.node_count(); ++k) nodes.push_back(node_json(path, clip.node(k), clip.frame_count));
    ojson j = {{"file", path}, {"file_bytes", file_bytes}};
    for (const auto& [key, value] : nodes[0].items()) j[key] = value;  // the first node at the top level
    j["fps"] = clip.fps;
    j["time_origin_frame"] = clip.time_origin_frame;
    j["frames"] = {clip.start_frame, clip.start_frame + clip.frame_count - 1};
    j["frame_count"] = clip.frame_count;
    j["nodes"] = std::move(nodes);
    j["provenance"] = provenance.is_discarded() ? ojson() : provenance;
    std::printf("%s\n", j.dump(1).c_str());
    return 0;
  }
  std::printf("%s: %.1f MB (%.0f bytes), %zu node%s\n", path.c_str(), file_bytes / 1e6, file_bytes, clip.node_count(),
              clip.node_count() == 1 ? "" : "s");
  std::printf("  animation performance: frames %d-%d (%d), %.3f fps, time 0 = frame %d\n", clip.start_frame,
              clip.start_frame + clip.frame_count - 1, clip.frame_count, clip.fps, clip.time_origin_frame);
  for (size_t k = 0; k < clip.node_count(); ++k) print_node(path, clip.node(k), clip.frame_count);
  if (!provenance.is_discarded() && provenance.is_object()) {
    if (provenance.contains("rig")) std::printf("  rig: %s\n", provenance["rig"].dump().c_str());
    if (provenance.contains("capture")) std::printf("  capture: %s\n", provenance["capture"].dump().c_str());
    if (provenance.contains("merged_from"))
      std::printf("  merged from: %s\n", provenance["merged_from"].dump().c_str());
    if (provenance.contains("retargeted"))
      std::printf("  retargeted: %s\n", provenance["retargeted"].dump().c_str());
    if (provenance.contains("options")) std::printf("  options: %s\n", provenance["options"].dump().c_str());
  }
  return 0;
}

}  // namespace oris::cli
