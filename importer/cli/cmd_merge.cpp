// `oris merge CHUNK.glb... --out SHOT.glb`: joins performance clips solved as chunks of one shot
// (`oris solve --frames A-B`) into one clip. The chunks must hold the same mesh, fps, time origin and
// corrective vertex set and, sorted by start frame, follow each other without gap or overlap.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "clip_file.h"
#include "commands.h"
#include "oris/gltf/clip.h"
#include "oris/importer/atomic_file.h"
#include "oris/importer/input_error.h"

namespace oris::cli {

namespace {

namespace fs = std::filesystem;

struct Chunk {
  std::string file;
  gltf::Clip clip;
};

std::string frames_text(const gltf::Clip& c) {
  return std::to_string(c.start_frame) + "-" + std::to_string(int64_t{c.start_frame} + c.frame_count - 1);
}

// Refuses `b` unless it holds what `a` holds apart from its frames.
void check_same_setup(const Chunk& a, const Chunk& b) {
  const gltf::GltfMesh &ma = a.clip.mesh, &mb = b.clip.mesh;
  const std::string than = " as " + a.file;
  if (mb.vertex_count() != ma.vertex_count())
    throw InputError(b.file, "mesh", std::to_string(ma.vertex_count()) + " vertices" + than + ", found " +
                                         std::to_string(mb.vertex_count()));
  if (mb.target_names != ma.target_names)
    throw InputError(b.file, "mesh.extras.targetNames", "the same morph targets, in the same order," + than);
  if (mb.indices != ma.indices) throw InputError(b.file, "mesh indices", "the same triangles" + than);
  if (mb.positions != ma.positions) throw InputError(b.file, "mesh POSITION", "the same neutral positions" + than);
  for (size_t t = 0; t < ma.target_count(); ++t)
    if (mb.target_deltas[t] != ma.target_deltas[t])
      throw InputError(b.file, "mesh targets[" + std::to_string(t) + "] (" + ma.target_names[t] + ")",
                       "the same blendshape deltas" + than);
  if (b.clip.fps != a.clip.fps)
    throw InputError(b.file, "extras.oris_clip.fps",
                     message_number(a.clip.fps) + than + ", found " + message_number(b.clip.fps));
  if (b.clip.time_origin_frame != a.clip.time_origin_frame)
    throw InputError(b.file, "extras.oris_clip.time_origin_frame",
                     std::to_string(a.clip.time_origin_frame) + than + ", found " +
                         std::to_string(b.clip.time_origin_frame));
  if (b.clip.correctives.has_value() != a.clip.correctives.has_value())
    throw InputError(b.file, "ORIS_corrective_deltas",
                     std::string(a.clip.correctives ? "correctives" : "no correctives") + than);
  if (a.clip.correctives && b.clip.correctives->vertices != a.clip.correctives->vertices)
    throw InputError(b.file, "ORIS_corrective_deltas.vertices", "the same corrective vertex set" + than);
}

}  // namespace

int run_merge(int argc, char** argv) {
  ArgParser args("oris merge",
                 "Joins performance clips solved as chunks of one shot (oris solve --frames A-B) into one clip: same "
                 "mesh, fps and corrective vertices; consecutive frames without gap or overlap, in any order.");
  args.positional_list("CHUNK.glb", "the chunk clips", 1);
  args.option("out", "SHOT.glb", "the merged clip to write", true);
  if (!args.parse(argc, argv)) return 0;

  std::vector<Chunk> chunks;
  for (const std::string& file : args.list("CHUNK.glb")) chunks.push_back({file, read_clip_file(file)});
  std::stable_sort(chunks.begin(), chunks.end(),
                   [](const Chunk& a, const Chunk& b) { return a.clip.start_frame < b.clip.start_frame; });
  for (size_t i = 1; i < chunks.size(); ++i) {
    const Chunk &prev = chunks[i - 1], &next = chunks[i];
    check_same_setup(chunks[0], next);
    const int64_t expected = int64_t{prev.clip.start_frame} + prev.clip.frame_count;
    if (next.clip.start_frame != expected)
      throw InputError(next.file, "extras.oris_clip.start_frame",
                       "frame " + std::to_string(expected) + " right after " + prev.file + " (frames " +
                           frames_text(prev.clip) + "); found frames " + frames_text(next.clip) + ", " +
                           (next.clip.start_frame > expected ? "a gap" : "an overlap"));
  }

  gltf::Clip merged = std::move(chunks[0].clip);
  size_t frames = 0, weights = 0, deltas = 0;
  for (const Chunk& c : chunks) {
    frames += static_cast<size_t>(c.clip.frame_count);
    weights += c.clip.weights.size();
    if (c.clip.correctives) deltas += c.clip.correctives->deltas.size();
  }
  merged.weights.reserve(weights);
  if (merged.correctives) merged.correctives->deltas.reserve(deltas);
  for (size_t i = 1; i < chunks.size(); ++i) {
    const gltf::Clip& c = chunks[i].clip;
    merged.weights.insert(merged.weights.end(), c.weights.begin(), c.weights.end());
    if (merged.correctives)
      merged.correctives->deltas.insert(merged.correctives->deltas.end(), c.correctives->deltas.begin(),
                                        c.correctives->deltas.end());
  }
  if (frames > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw InputError(chunks.back().file, "extras.oris_clip.frame_count", "fewer than 2^31 frames in all");
  merged.frame_count = static_cast<int>(frames);
  nlohmann::json provenance = nlohmann::json::parse(merged.provenance_json);
  nlohmann::json merged_from = nlohmann::json::array();
  for (const Chunk& c : chunks) merged_from.push_back(fs::path(c.file).filename().string());
  provenance["merged_from"] = std::move(merged_from);
  merged.provenance_json = provenance.dump();

  const std::string out = args.get("out");
  std::error_code ec;
  if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path(), ec);
  write_clip_file(merged, out);
  std::printf("%s: %zu chunks, frames %s, %d frames, %zu targets%s, %zu bytes\n", out.c_str(), chunks.size(),
              frames_text(merged).c_str(), merged.frame_count, merged.mesh.target_count(),
              merged.correctives ? ", correctives" : "", static_cast<size_t>(fs::file_size(out)));
  return 0;
}

}  // namespace oris::cli
