// `oris inspect CLIP.glb [--json]`: what a performance clip holds: its node and mesh, morph targets,
// frames and fps, the corrective codec and how many bytes each part takes, and its provenance.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "arg_parser.h"
#include "clip_file.h"
#include "commands.h"
#include "oris/gltf/clip.h"

namespace oris::cli {

int run_inspect(int argc, char** argv) {
  ArgParser args("oris inspect", "What a performance clip holds: node, mesh, targets, frames, correctives, sizes.");
  args.positional("clip", "CLIP.glb, written by `oris solve` or `oris merge`");
  args.flag("json", "print it as JSON instead of text");
  if (!args.parse(argc, argv)) return 0;
  const std::string path = args.get("clip");
  const gltf::Clip clip = read_clip_file(path);
  std::error_code ec;
  const auto file_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  const gltf::GltfMesh& m = clip.mesh;
  const double mesh_bytes = 4.0 * (m.positions.size() + m.indices.size());
  double target_values = 0.0;
  for (const auto& d : m.target_deltas) target_values += static_cast<double>(d.size());
  const double weights_bytes = 4.0 * static_cast<double>(clip.weights.size());
  const size_t corrective_vertices = clip.correctives ? clip.correctives->vertices.size() : 0;
  const double corrective_bytes =
      clip.correctives ? 4.0 * static_cast<double>(clip.correctives->deltas.size() + corrective_vertices) : 0.0;
  // The largest corrective displacement of any vertex in any frame, metres.
  double largest = 0.0;
  if (clip.correctives)
    for (size_t i = 0; i + 2 < clip.correctives->deltas.size(); i += 3) {
      const float* d = clip.correctives->deltas.data() + i;
      largest = std::max(largest, std::sqrt(double{d[0]} * d[0] + double{d[1]} * d[1] + double{d[2]} * d[2]));
    }
  nlohmann::ordered_json provenance = nlohmann::ordered_json::parse(clip.provenance_json, nullptr, false);

  if (args.has("json")) {
    nlohmann::ordered_json j = {
        {"file", path},
        {"file_bytes", file_bytes},
        {"node", clip.node_name},
        {"vertices", m.vertex_count()},
        {"triangles", m.triangle_count()},
        {"targets", m.target_names},
        {"fps", clip.fps},
        {"time_origin_frame", clip.time_origin_frame},
        {"frames", {clip.start_frame, clip.start_frame + clip.frame_count - 1}},
        {"frame_count", clip.frame_count},
        {"correctives",
         clip.correctives ? nlohmann::ordered_json{{"codec", "raw"},
                                                   {"vertices", corrective_vertices},
                                                   {"bytes", corrective_bytes},
                                                   {"bytes_per_frame", corrective_bytes / clip.frame_count},
                                                   {"largest_displacement_mm", largest * 1000.0}}
                          : nlohmann::ordered_json()},
        {"provenance", provenance.is_discarded() ? nlohmann::ordered_json() : provenance}};
    std::printf("%s\n", j.dump(1).c_str());
    return 0;
  }
  std::printf("%s: %.1f MB\n", path.c_str(), file_bytes / 1e6);
  std::printf("  node %s: %zu vertices, %zu triangles, %zu morph targets (%.1f MB mesh, %.1f MB targets as floats)\n",
              clip.node_name.c_str(), m.vertex_count(), m.triangle_count(), m.target_count(), mesh_bytes / 1e6,
              4.0 * target_values / 1e6);
  std::printf("  animation performance: frames %d-%d (%d), %.3f fps, time 0 = frame %d; weights %.1f KB\n",
              clip.start_frame, clip.start_frame + clip.frame_count - 1, clip.frame_count, clip.fps,
              clip.time_origin_frame, weights_bytes / 1e3);
  if (clip.correctives)
    std::printf("  correctives (ORIS_corrective_deltas): codec raw, %zu vertices, %.1f MB, %.1f KB per frame, "
                "largest displacement %.3f mm\n",
                corrective_vertices, corrective_bytes / 1e6, corrective_bytes / clip.frame_count / 1e3, largest * 1000.0);
  else
    std::printf("  correctives: none (solved with --no-correctives)\n");
  if (!provenance.is_discarded() && provenance.is_object()) {
    if (provenance.contains("rig")) std::printf("  rig: %s\n", provenance["rig"].dump().c_str());
    if (provenance.contains("capture")) std::printf("  capture: %s\n", provenance["capture"].dump().c_str());
    if (provenance.contains("merged_from")) std::printf("  merged from: %s\n", provenance["merged_from"].dump().c_str());
    if (provenance.contains("options")) std::printf("  options: %s\n", provenance["options"].dump().c_str());
  }
  return 0;
}

}  // namespace oris::cli
