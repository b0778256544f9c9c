// `oris bake CLIP.glb --node actor --pc2 OUT.pc2 [--no-correctives] [--overrides O.json] [--portable]`:
// every frame of a performance clip as a mesh, written as a PC2 in metres with start_frame = the clip's
// first frame:
//   default            the clip played through the runtime library (oris_runtime_gltf's load_clip and a
//                      runtime::Player at each sample's time): neutral + sum_k w_k shape_k + the exact
//                      corrective (raw, or decoded from the pca_residual stream), in float32 as a game
//                      evaluates it;
//   --no-correctives   the blendshapes only (the Player with its correctives off);
//   --overrides O.json animator overrides (spec/formats.md), read by the importer's reader, compiled by
//                      the runtime for the node (an unknown target or node is an error naming it) and
//                      applied by the Player, corrective_amount included;
//   --portable         every glTF morph target with its animated weight (the rig's shapes and the
//                      portable corrective targets): what a viewer that knows no oris extension shows.
//                      Not a runtime path: summed here in double, rounded to float32 once per vertex.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "overrides_warning.h"
#include "oris/gltf/clip.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/loader/load_clip.h"
#include "oris/runtime/player.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

std::string creature_note(const std::string& node) {
  return node == "creature" ? " (a creature node comes from `oris retarget --clip CLIP.glb --creature CREATURE.glb`)"
                            : "";
}

gltf::Clip read_clip_node(const std::string& path, const std::string& node) {
  try {
    return gltf::read_clip(path, node);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field() == "nodes" ? "--node " + node : e.field(), e.expected() + creature_note(node));
  }
}

// A baked frame whose positions are not finite float32 (weights of absurd size in the clip, or overrides
// stacked past it): bad input naming what made it, never a PC2 error naming the output.
void require_finite_sample(const std::vector<float>& sample, const std::string& blame, int frame) {
  for (const float v : sample)
    if (!std::isfinite(v))
      throw InputError(blame, "frame " + std::to_string(frame),
                       "weights that give a mesh of finite float32 positions (this frame's do not)");
}

// positions (#V x 3, double) += weight x delta (#V x 3 floats).
void add_weighted(std::vector<double>& positions, double weight, const std::vector<float>& delta) {
  if (weight == 0.0) return;
  for (size_t i = 0; i < positions.size(); ++i) positions[i] += weight * static_cast<double>(delta[i]);
}

// --portable: the glTF morph targets summed as a viewer does (not the runtime).
void bake_portable(const std::string& path, const std::string& node, const std::string& out_path, bool quiet) {
  const gltf::Clip clip = read_clip_node(path, node);
  const gltf::GltfMesh& mesh = clip.mesh;
  const size_t vertices = mesh.vertex_count(), shapes = mesh.target_count();
  const auto frames = static_cast<size_t>(clip.frame_count);
  if (clip.weights.size() != frames * shapes)
    throw InputError(path, "animations.performance", "frame_count x #targets weights");
  const gltf::ClipPortableCorrectives* portable = clip.portable ? &*clip.portable : nullptr;
  const size_t portable_count = portable ? portable->target_deltas.size() : 0;
  if (portable && portable->weights.size() != frames * portable_count)
    throw InputError(path, "animations.performance", "frame_count x #targets weights for the portable targets");

  Pc2Writer pc2(out_path, static_cast<int>(vertices), clip.frame_count, static_cast<float>(clip.start_frame));
  std::vector<double> positions(vertices * 3);
  std::vector<float> sample(vertices * 3);
  for (size_t f = 0; f < frames; ++f) {
    positions.assign(mesh.positions.begin(), mesh.positions.end());
    for (size_t k = 0; k < shapes; ++k) add_weighted(positions, clip.weights[f * shapes + k], mesh.target_deltas[k]);
    for (size_t k = 0; k < portable_count; ++k)
      add_weighted(positions, portable->weights[f * portable_count + k], portable->target_deltas[k]);
    for (size_t i = 0; i < positions.size(); ++i) sample[i] = static_cast<float>(positions[i]);
    require_finite_sample(sample, path, clip.start_frame + static_cast<int>(f));
    pc2.add_sample(sample.data());
  }
  pc2.commit();
  if (!quiet)
    std::printf("%s: %zu frames from %d, %zu vertices, node %s: %s\n", out_path.c_str(), frames, clip.start_frame,
                vertices, clip.node_name.c_str(),
                portable ? "the glTF morph targets (shapes + portable correctives)"
                         : "the glTF morph targets (the clip has no portable correctives)");
}

std::shared_ptr<const runtime::Clip> load_runtime_clip(const std::string& path) {
  try {
    return loader::load_clip(path);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
}

}  // namespace

int run_bake(int argc, char** argv) {
  ArgParser args("oris bake",
                 "Every frame of a performance clip as a mesh (PC2, metres), played through the runtime library: "
                 "neutral + weighted blendshapes (after the animator overrides) + the exact corrective, or what a "
                 "plain glTF viewer shows.");
  args.positional("clip", "CLIP.glb, written by `oris solve`, `oris merge` or `oris retarget`");
  args.option("node", "actor|creature", "the clip's node to bake", true);
  args.option("pc2", "OUT.pc2", "the point cache to write (start_frame = the clip's first frame)", true);
  args.flag("no-correctives", "the blendshapes only, without the corrective");
  args.flag("portable", "only the glTF morph targets: the rig's shapes and the portable corrective targets with "
                        "their animated weights (what a viewer without the ORIS_corrective_deltas extension shows)");
  args.option("overrides", "O.json", "animator weight overrides (oris.overrides, spec/formats.md) applied by the "
                                     "runtime's playback, corrective_amount included");
  args.flag("quiet", "no summary");
  if (!args.parse(argc, argv)) return 0;
  const bool portable = args.has("portable"), no_correctives = args.has("no-correctives");
  if (portable && no_correctives)
    throw UsageError("oris bake: --portable and --no-correctives exclude each other (--portable plays the "
                     "portable corrective targets)");
  if (portable && args.has("overrides"))
    throw UsageError("oris bake: --portable and --overrides exclude each other (--portable is what a plain glTF "
                     "viewer shows; overrides are applied by the runtime's playback)");
  const std::string path = args.get("clip"), node = args.get("node"), out_path = args.get("pc2");
  CommandFiles files("oris bake");
  files.input("CLIP.glb", path);
  if (args.has("overrides")) files.input("--overrides", args.get("overrides"));
  files.output("--pc2", out_path);
  files.check();
  if (portable) {
    bake_portable(path, node, out_path, args.has("quiet"));
    files.commit();
    return 0;
  }

  const std::shared_ptr<const runtime::Clip> clip = load_runtime_clip(path);
  const int node_index = clip->find_node(node);
  if (node_index < 0) {
    std::string names;
    for (const std::string& n : clip->node_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(path, "--node " + node, "a node of the clip (it has " + names + ")" + creature_note(node));
  }
  runtime::Player player(clip, static_cast<size_t>(node_index));
  player.set_correctives_enabled(!no_correctives);
  if (args.has("overrides")) {
    const std::string overrides_path = args.get("overrides");
    const Overrides overrides = read_overrides(overrides_path);
    warn_overrides_outside_clip(overrides, clip->start_frame(), clip->last_frame(), overrides_path, path);
    std::string error;
    if (!player.set_overrides(overrides, &error))  // runtime::compile_overrides for this node
      throw InputError(overrides_path, "", "overrides that apply to " + path + " (" + error + ")");
  }

  const runtime::ClipNode& runtime_node = player.node();
  const size_t vertices = runtime_node.vertex_count();
  Pc2Writer pc2(out_path, static_cast<int>(vertices), clip->frame_count(), static_cast<float>(clip->start_frame()));
  std::vector<float> sample(vertices * 3);
  for (int i = 0; i < clip->frame_count(); ++i) {
    const double time_s = (clip->start_frame() + i - clip->time_origin_frame()) / clip->fps();
    if (!player.evaluate(time_s, runtime::StridedSpan<float>::packed(runtime::Span<float>(sample))))
      throw InputError(path, "frame " + std::to_string(clip->start_frame() + i), "a frame the runtime can evaluate");
    require_finite_sample(sample, args.has("overrides") ? args.get("overrides") : path, clip->start_frame() + i);
    pc2.add_sample(sample.data());
  }
  pc2.commit();
  files.commit();

  if (!args.has("quiet")) {
    const runtime::NodeCorrectives& c = runtime_node.correctives();
    const bool exact = !no_correctives && c.present() && player.overrides().corrective_amount != 0;
    const char* what = no_correctives ? "blendshapes only"
                       : exact        ? "blendshapes + exact correctives"
                       : c.present()  ? "blendshapes (corrective_amount 0)"
                                      : "blendshapes (the clip has no correctives)";
    std::printf("%s: %d frames from %d, %zu vertices, node %s: %s%s%s, %zu overrides\n", out_path.c_str(),
                clip->frame_count(), clip->start_frame(), vertices, runtime_node.name().c_str(), what,
                exact ? ", codec " : "", exact ? gltf::corrective_codec_name(c.raw.empty() ? gltf::CorrectiveCodec::kPcaResidual
                                                                   : gltf::CorrectiveCodec::kRaw)
                      : "",
                player.overrides().overrides.size());
  }
  return 0;
}

}  // namespace oris::cli
