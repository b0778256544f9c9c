// `oris retarget --clip ACTOR.glb --creature CREATURE.glb --out OUT.glb [--rig R.rig.json]
// [--lip-threshold D] [--lip-end-points FILE.json] [--no-lip-sync] [--threads N] ...`: the actor's
// performance played by a creature of the same topology (paper section 5.1; clip_retarget.h):
// the creature rig's shapes (its own where it has the actor's target names, else deformation-transferred),
// the actor's weights, every frame's corrective transferred by the same factored system plus the lip-sync
// deformer's dV, compressed like the actor's (codec, tolerance, portable targets). Writes one clip with
// both nodes, the actor's unchanged, atomically.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "arg_parser.h"
#include "oris/importer/codec/clip_corrective_encoding.h"
#include "clip_file.h"
#include "command_files.h"
#include "corrective_flags.h"
#include "commands.h"
#include "oris/importer/retarget/clip_retarget.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/retarget/lip_sync_deformer.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

namespace fs = std::filesystem;

// The actor's rig description: --rig, else the clip provenance's "rig" (as given to `oris solve`:
// relative to the working folder, else to the clip's folder). Empty when neither names a file.
std::string find_rig_description(const std::string& given, const gltf::Clip& clip, const std::string& clip_path) {
  if (!given.empty()) return given;
  const nlohmann::json provenance = nlohmann::json::parse(clip.provenance_json, nullptr, false);
  if (!provenance.is_object() || !provenance.contains("rig") || !provenance["rig"].is_string()) return "";
  const fs::path rig = provenance["rig"].get<std::string>();
  std::error_code ec;
  if (fs::is_regular_file(rig, ec)) return rig.string();
  const fs::path beside = fs::path(clip_path).parent_path() / rig;
  if (rig.is_relative() && fs::is_regular_file(beside, ec)) return beside.string();
  return "";
}

// The actor's codec and tolerances, for the creature's correctives: the actor clip's own codec and
// tolerance, portable targets when it has them (at the tolerance its provenance recorded, else 0.5 mm).
ClipCorrectiveOptions actor_codec(const gltf::Clip& clip) {
  ClipCorrectiveOptions codec;
  if (clip.correctives) {
    codec.codec = clip.correctives->codec;
    if (codec.codec == gltf::CorrectiveCodec::kPcaResidual) codec.encode.tolerance_mm = clip.correctives->tolerance_mm;
  }
  codec.encode.portable = clip.portable.has_value();
  const nlohmann::json provenance = nlohmann::json::parse(clip.provenance_json, nullptr, false);
  if (provenance.is_object() && provenance.contains("options") && provenance["options"].is_object()) {
    const nlohmann::json& options = provenance["options"];
    if (options.contains("corrective_codec") && options["corrective_codec"].is_object()) {
      const nlohmann::json& c = options["corrective_codec"];
      if (c.contains("portable_tolerance_mm") && c["portable_tolerance_mm"].is_number() &&
          c["portable_tolerance_mm"].get<double>() > 0)
        codec.encode.portable_tolerance_mm = c["portable_tolerance_mm"].get<double>();
    }
  }
  return codec;
}

}  // namespace

int run_retarget(int argc, char** argv) {
  ArgParser args("oris retarget",
                 "The actor's performance on a creature of the same topology: the creature rig (its own shapes where "
                 "it has the actor's target names, else deformation-transferred onto its neutral), the actor's "
                 "weights, every frame's corrective deformation-transferred (plus the lip-sync deformer's), "
                 "compressed like the actor's. Writes one clip with both nodes (the actor unchanged).");
  args.option("clip", "ACTOR.glb", "the actor's clip (`oris solve` or `oris merge`)", true);
  args.option("creature", "CREATURE.glb", "the creature rig (`oris rig creature`): the actor's topology", true);
  args.option("out", "OUT.glb", "the clip to write: nodes actor and creature", true);
  args.option("creature-mesh", "NAME", "the creature mesh when the file has several (default: the only one, else "
                                       "the first with morph targets)");
  args.option("rig", "R.rig.json", "the actor's rig description (anchors: fixed_vertices; the lip contours); "
                                   "default: the rig in the clip's provenance");
  args.option("lip-threshold", "D", "the talking portion's half-width as a ratio of half the actor's mouth-corner "
                                    "distance (lip_sync_deformer.h)", false, "1.0");
  args.option("lip-end-points", "FILE.json", "per-frame end points of the talking portion (oris.lip_end_points)");
  args.flag("no-lip-sync", "no lip-sync deformer: the creature's correctives are the transferred ones alone");
  const CorrectiveFlags flags{/*rank=*/false, /*portable=*/false, "as the actor's clip"};
  add_corrective_flags(args, flags);
  args.option("corrective-vertex-fraction", "F", "a creature vertex carries a corrective when some frame moves it "
                                                 "more than F x the tolerance (raw: x 0.1 mm)", false, "0.05");
  args.option("threads", "N", "worker threads (the result does not depend on it)", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  args.flag("quiet", "no progress bar and summary");
  if (!args.parse(argc, argv)) return 0;

  const auto start = std::chrono::steady_clock::now();
  const std::string clip_path = args.get("clip"), creature_path = args.get("creature"), out = args.get("out");
  const bool quiet = args.has("quiet"), lip_sync = !args.has("no-lip-sync");
  const long threads = args.get_int("threads");
  if (threads < 1 || threads > 256) throw UsageError("oris retarget: --threads must be in 1..256");
  const double fraction = args.get_double("corrective-vertex-fraction");
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw UsageError("oris retarget: --corrective-vertex-fraction must be in [0, 1]");
  const double lip_threshold = args.get_double("lip-threshold");
  if (!(lip_threshold > 0.0)) throw UsageError("oris retarget: --lip-threshold must be > 0");
  if (!lip_sync && args.has("lip-end-points"))
    throw UsageError("oris retarget: --lip-end-points and --no-lip-sync exclude each other");
  CommandFiles files("oris retarget");
  files.input("--clip", clip_path);
  files.input("--creature", creature_path);
  for (const char* flag : {"rig", "lip-end-points"})
    if (args.has(flag)) files.input(std::string("--") + flag, args.get(flag));
  files.output_creating_folder("--out", out);
  files.check();

  gltf::Clip clip = read_clip_file(clip_path);
  if (clip.node_name == "creature")
    throw InputError(clip_path, "nodes", "an actor clip (its first node is named 'creature')");
  std::string dropped;
  for (const gltf::ClipNode& n : clip.more_nodes) dropped += (dropped.empty() ? "" : ", ") + n.node_name;
  clip.more_nodes.clear();
  const BlendshapeRig creature = load_rig_gltf(creature_path, args.get("creature-mesh"));

  ClipCorrectiveOptions codec = parse_corrective_flags(args, flags, "oris retarget", actor_codec(clip));
  codec.encode.threads = static_cast<int>(threads);

  const std::string rig_path = find_rig_description(args.get("rig"), clip, clip_path);
  std::optional<RigDescription> desc;
  if (!rig_path.empty()) desc = read_rig_description(rig_path);
  if (lip_sync && !desc)
    throw InputError(clip_path, "provenance.rig",
                     "the actor's rig description for the lip-sync deformer: the clip's provenance names none that "
                     "exists; give --rig R.rig.json, or --no-lip-sync");

  ClipRetargetOptions options;
  options.threads = static_cast<int>(threads);
  options.corrective_vertex_threshold_m =
      fraction * (codec.codec == gltf::CorrectiveCodec::kPcaResidual ? codec.encode.tolerance_mm : 0.1) * 1e-3;
  options.actor_description = desc ? &*desc : nullptr;
  options.lip_sync = lip_sync;
  options.lip.threshold = lip_threshold;
  if (args.has("lip-end-points")) options.lip_end_points = read_lip_end_points(args.get("lip-end-points"));
  ClipRetargetResult retargeted;
  {
    Progress progress("retarget", clip.frame_count, quiet);
    options.on_frame = [&](int, int) { progress.advance(); };
    retargeted = retarget_clip(clip, creature, clip_path, creature_path, options);
  }

  gltf::ClipNode& node = retargeted.creature;
  std::optional<ClipCorrectiveSummary> summary;
  if (node.correctives) {
    try {
      summary = encode_clip_correctives(node, clip.frame_count, codec);
    } catch (const std::invalid_argument& e) {  // options the encoder refuses for this clip
      throw UsageError(std::string("oris retarget: ") + e.what());
    }
  }

  nlohmann::json provenance = nlohmann::json::parse(clip.provenance_json);
  nlohmann::json lip = false;
  if (lip_sync)
    lip = {{"threshold", lip_threshold},
           {"end_points", args.has("lip-end-points") ? nlohmann::json(args.get("lip-end-points")) : nlohmann::json()}};
  provenance["retargeted"] = {{"tool", "oris retarget"},
                              {"creature", creature_path},
                              {"rig", rig_path.empty() ? nlohmann::json() : nlohmann::json(rig_path)},
                              {"shapes_from_creature", retargeted.shapes_from_creature},
                              {"shapes_transferred", retargeted.shapes_transferred},
                              {"lip_sync", lip},
                              {"corrective_codec", corrective_options_json(codec)}};
  clip.provenance_json = provenance.dump();
  clip.more_nodes.push_back(std::move(node));
  write_clip_file(clip, out);
  files.commit();

  if (!quiet) {
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const gltf::ClipNode& c = clip.more_nodes.back();
    std::printf("%s: nodes actor and creature, %d frames, %zu vertices; %d shapes from %s, %d transferred%s\n",
                out.c_str(), clip.frame_count, c.mesh.vertex_count(), retargeted.shapes_from_creature,
                creature_path.c_str(), retargeted.shapes_transferred,
                dropped.empty() ? "" : (" (replaced node " + dropped + ")").c_str());
    if (summary)
      std::printf("creature correctives: %zu vertices, largest %.3f mm (lip sync %s%.3f mm), codec %s, max error %.3f "
                  "mm%s\n",
                  summary->vertices, retargeted.largest_corrective_mm, lip_sync ? "up to " : "off, ",
                  retargeted.largest_lip_mm, gltf::corrective_codec_name(summary->codec), summary->max_error_mm,
                  summary->portable ? (", " + std::to_string(summary->portable_targets) + " portable targets").c_str()
                                    : "");
    else
      std::printf("creature correctives: none\n");
    std::printf("time: %.2f s (factor %.2f s, shapes %.2f s, correctives %.2f s, encode %.2f s), %ld threads\n",
                total_s, retargeted.factor_s, retargeted.shapes_s, retargeted.correctives_s,
                summary ? summary->encode_ms / 1000.0 : 0.0, threads);
  }
  return 0;
}

}  // namespace oris::cli
