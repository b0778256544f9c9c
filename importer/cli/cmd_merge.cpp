// `oris merge CHUNK.glb... --out SHOT.glb`: joins performance clips solved as chunks of one shot
// (`oris solve --frames A-B`) into one clip. The chunks must hold the same mesh, fps, time origin and
// corrective vertex set and, sorted by start frame, follow each other without gap or overlap. Their
// exact correctives (raw or pca_residual) are decoded and joined, then stored as
// --corrective-codec says, with the portable targets rebuilt for the whole shot (clip_corrective_encoding.h).
// Chunks hold the actor only: a clip with a second node (`oris retarget`'s) is refused, since
// retargeting runs once on the merged shot.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "arg_parser.h"
#include "oris/importer/codec/clip_corrective_encoding.h"
#include "clip_file.h"
#include "command_files.h"
#include "corrective_flags.h"
#include "commands.h"
#include "oris/gltf/clip.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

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

// Reads every chunk; a chunk that also holds a retargeted node is refused.
std::vector<Chunk> read_chunks(const std::vector<std::string>& files) {
  std::vector<Chunk> chunks;
  for (const std::string& file : files) {
    chunks.push_back({file, read_clip_file(file)});
    const gltf::Clip& c = chunks.back().clip;
    if (!c.more_nodes.empty())  // chunks are the actor's solves; retargeting runs once on the merged shot
      throw InputError(file, "nodes",
                       "a one-node clip (the actor's solve, as `oris solve --frames` writes it); it also holds node '" +
                           c.more_nodes.front().node_name +
                                      "': merge the actor chunks, then `oris retarget` the merged shot");
  }
  return chunks;
}

// Sorts the chunks by start frame and refuses any that differs from the first in its setup or does not
// start right after the one before it.
void sort_and_check_chunks(std::vector<Chunk>& chunks) {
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
}

// The frames and weights of all chunks together; more than an int's frames are refused.
struct ChunkTotals {
  size_t frames = 0, weights = 0;
};

ChunkTotals chunk_totals(const std::vector<Chunk>& chunks) {
  ChunkTotals totals;
  for (const Chunk& c : chunks) {
    totals.frames += static_cast<size_t>(c.clip.frame_count);
    totals.weights += c.clip.weights.size();
  }
  if (totals.frames > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw InputError(chunks.back().file, "extras.oris_clip.frame_count", "fewer than 2^31 frames in all");
  return totals;
}

// The exact correctives of every chunk, decoded (raw: copied) and joined: frames x #C x 3, metres.
std::vector<float> joined_correctives(const std::vector<Chunk>& chunks, size_t frames) {
  std::vector<float> deltas;
  if (chunks[0].clip.correctives) {
    deltas.reserve(frames * chunks[0].clip.correctives->vertices.size() * 3);
    for (const Chunk& c : chunks) {
      try {
        const gltf::ClipCorrectiveDecoder decoder(c.clip);
        for (int i = 0; i < c.clip.frame_count; ++i) {
          const std::vector<float> frame = decoder.decode(i);
          deltas.insert(deltas.end(), frame.begin(), frame.end());
        }
      } catch (const gltf::GltfError& e) {  // read_clip checked the stream already: not expected
        throw InputError(c.file, "ORIS_corrective_deltas", e.expected());
      }
    }
  }
  return deltas;
}

// The merged clip's correctives: the joined exact ones, stored as the codec says (portable targets
// rebuilt), and the codec's options recorded in the provenance.
void encode_merged_correctives(gltf::Clip& merged, std::vector<float>&& deltas, const ClipCorrectiveOptions& codec,
                               const std::string& out, nlohmann::json& provenance) {
  gltf::ClipCorrectives& c = *merged.correctives;
  c.codec = gltf::CorrectiveCodec::kRaw;
  c.deltas = std::move(deltas);
  std::string().swap(c.stream);
  c.tolerance_mm = c.max_error_mm = 0;
  try {
    encode_clip_correctives(merged, codec);
  } catch (const std::invalid_argument& e) {  // sizes and values were checked when reading: not expected
    throw InputError(out, "ORIS_corrective_deltas",
                     std::string("correctives that encode (") + e.what() + ")");
  }
  if (!provenance.contains("options") || !provenance["options"].is_object())
    provenance["options"] = nlohmann::json::object();
  provenance["options"]["corrective_codec"] = corrective_options_json(codec);
}

// The line printed for the merged clip.
void print_merge_summary(const gltf::Clip& merged, const std::string& out, size_t chunk_count) {
  std::string correctives;
  if (merged.correctives)
    correctives = std::string(", correctives ") + gltf::corrective_codec_name(merged.correctives->codec) +
                  (merged.portable ? " + " + std::to_string(merged.portable->target_deltas.size()) + " portable targets"
                                   : std::string());
  std::printf("%s: %zu chunks, frames %s, %d frames, %zu targets%s, %zu bytes\n", out.c_str(), chunk_count,
              frames_text(merged).c_str(), merged.frame_count, merged.mesh.target_count(), correctives.c_str(),
              static_cast<size_t>(fs::file_size(out)));
}

}  // namespace

int run_merge(int argc, char** argv) {
  ArgParser args("oris merge",
                 "Joins performance clips solved as chunks of one shot (oris solve --frames A-B) into one clip: same "
                 "mesh, fps and corrective vertices; consecutive frames without gap or overlap, in any order. Each "
                 "chunk's exact correctives are decoded and joined, then stored as --corrective-codec says, and the "
                 "portable corrective targets are rebuilt for the whole shot (the chunks' own are dropped). Raw "
                 "chunks join exactly; re-encoding adds the tolerances: a pca_residual chunk's decoded error (up to "
                 "its tolerance) plus --corrective-tolerance-mm, so farm chunks are best written with "
                 "`oris solve --corrective-codec raw` and compressed once here.");
  args.positional_list("CHUNK.glb", "the chunk clips", 1);
  args.option("out", "SHOT.glb", "the merged clip to write", true);
  const CorrectiveFlags flags{/*rank=*/false, /*portable=*/true, ""};  // errors against the joined chunks
  add_corrective_flags(args, flags);
  args.option("threads", "N", "encode threads (the result does not depend on it)", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  if (!args.parse(argc, argv)) return 0;

  ClipCorrectiveOptions codec = parse_corrective_flags(args, flags, "oris merge", {});
  const long threads = args.get_int("threads");
  if (threads < 1 || threads > 256) throw UsageError("oris merge: --threads must be in 1..256");
  codec.encode.threads = static_cast<int>(threads);

  const std::string out = args.get("out");
  CommandFiles files("oris merge");
  for (const std::string& file : args.list("CHUNK.glb")) files.input("CHUNK.glb", file);
  files.output_creating_folder("--out", out);
  files.check();

  std::vector<Chunk> chunks = read_chunks(args.list("CHUNK.glb"));
  sort_and_check_chunks(chunks);
  const ChunkTotals totals = chunk_totals(chunks);
  std::vector<float> deltas = joined_correctives(chunks, totals.frames);

  gltf::Clip merged = std::move(chunks[0].clip);
  merged.weights.reserve(totals.weights);
  for (size_t i = 1; i < chunks.size(); ++i)
    merged.weights.insert(merged.weights.end(), chunks[i].clip.weights.begin(), chunks[i].clip.weights.end());
  merged.frame_count = static_cast<int>(totals.frames);
  merged.portable.reset();
  nlohmann::json provenance = nlohmann::json::parse(merged.provenance_json);
  if (merged.correctives) encode_merged_correctives(merged, std::move(deltas), codec, out, provenance);
  nlohmann::json merged_from = nlohmann::json::array();
  for (const Chunk& c : chunks) merged_from.push_back(fs::path(c.file).filename().string());
  provenance["merged_from"] = std::move(merged_from);
  merged.provenance_json = provenance.dump();

  write_clip_file(merged, out);
  files.commit();
  print_merge_summary(merged, out, chunks.size());
  return 0;
}

}  // namespace oris::cli
