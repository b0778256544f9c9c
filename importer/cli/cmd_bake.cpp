// `oris bake CLIP.glb --node actor --pc2 OUT.pc2 [--no-correctives] [--portable]`: every frame of a
// performance clip as a mesh, written as a PC2 in metres with start_frame = the clip's first frame:
//   default            neutral + sum_k w_k shape_k + the exact corrective (ORIS_corrective_deltas, raw or
//                      decoded from the pca_residual stream by the runtime's CorrectiveStream);
//   --no-correctives   the blendshapes only;
//   --portable         every glTF morph target with its animated weight (the rig's shapes and the
//                      portable corrective targets): what a viewer that knows no oris extension shows.
// Sums are in double, rounded to float32 once per vertex. `--overrides` (animator weight overrides) is
// applied by the runtime's playback (issue 6), which is not built yet: it is refused, not ignored.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "commands.h"
#include "oris/gltf/clip.h"
#include "oris/importer/input_error.h"
#include "oris/importer/point_cache_io.h"

namespace oris::cli {

namespace {

gltf::Clip read_clip_node(const std::string& path, const std::string& node) {
  try {
    return gltf::read_clip(path, node);
  } catch (const gltf::GltfError& e) {
    std::string expected = e.expected();
    if (node == "creature" && e.field() == "nodes")
      expected += " (a creature node comes from `oris retarget`, issue 7, not built yet)";
    throw InputError(e.file(), e.field() == "nodes" ? "--node " + node : e.field(), expected);
  }
}

// positions (#V x 3, double) += weight x delta (#V x 3 floats).
void add_weighted(std::vector<double>& positions, double weight, const std::vector<float>& delta) {
  if (weight == 0.0) return;
  for (size_t i = 0; i < positions.size(); ++i) positions[i] += weight * static_cast<double>(delta[i]);
}

}  // namespace

int run_bake(int argc, char** argv) {
  ArgParser args("oris bake",
                 "Every frame of a performance clip as a mesh (PC2, metres): neutral + weighted blendshapes + the "
                 "exact corrective (decoded as the runtime decodes it), or what a plain glTF viewer shows.");
  args.positional("clip", "CLIP.glb, written by `oris solve` or `oris merge`");
  args.option("node", "actor|creature", "the clip's node to bake", true);
  args.option("pc2", "OUT.pc2", "the point cache to write (start_frame = the clip's first frame)", true);
  args.flag("no-correctives", "the blendshapes only, without the corrective");
  args.flag("portable", "only the glTF morph targets: the rig's shapes and the portable corrective targets with "
                        "their animated weights (what a viewer without the ORIS_corrective_deltas extension shows)");
  args.option("overrides", "O.json", "animator weight overrides: applied by the runtime library (issue 6), not "
                                     "built yet; refused");
  args.flag("quiet", "no summary");
  if (!args.parse(argc, argv)) return 0;
  if (args.has("overrides"))
    throw UsageError("oris bake: --overrides is not built yet: animator overrides are applied by the runtime "
                     "library's playback (issue 6), which does not exist yet; bake without them");
  const bool portable = args.has("portable"), no_correctives = args.has("no-correctives");
  if (portable && no_correctives)
    throw UsageError("oris bake: --portable and --no-correctives exclude each other (--portable plays the "
                     "portable corrective targets)");
  const std::string path = args.get("clip"), node = args.get("node"), out_path = args.get("pc2");

  const gltf::Clip clip = read_clip_node(path, node);
  const gltf::GltfMesh& mesh = clip.mesh;
  const size_t vertices = mesh.vertex_count(), shapes = mesh.target_count();
  const auto frames = static_cast<size_t>(clip.frame_count);
  if (clip.weights.size() != frames * shapes)
    throw InputError(path, "animations.performance", "frame_count x #targets weights");

  const bool exact = !portable && !no_correctives && clip.correctives.has_value();
  std::optional<gltf::ClipCorrectiveDecoder> decoder;
  if (exact) {
    try {
      decoder.emplace(clip);
    } catch (const gltf::GltfError& e) {
      throw InputError(path, e.field(), e.expected());
    }
  }
  const gltf::ClipPortableCorrectives* portable_targets = portable && clip.portable ? &*clip.portable : nullptr;
  const size_t portable_count = portable_targets ? portable_targets->target_deltas.size() : 0;
  if (portable_targets && portable_targets->weights.size() != frames * portable_count)
    throw InputError(path, "animations.performance", "frame_count x #targets weights for the portable targets");

  Pc2Writer pc2(out_path, static_cast<int>(vertices), clip.frame_count, static_cast<float>(clip.start_frame));
  std::vector<double> positions(vertices * 3);
  std::vector<float> sample(vertices * 3), corrective(decoder ? decoder->vertex_count() * 3 : 0);
  for (size_t f = 0; f < frames; ++f) {
    positions.assign(mesh.positions.begin(), mesh.positions.end());
    for (size_t k = 0; k < shapes; ++k) add_weighted(positions, clip.weights[f * shapes + k], mesh.target_deltas[k]);
    for (size_t k = 0; k < portable_count; ++k)
      add_weighted(positions, portable_targets->weights[f * portable_count + k], portable_targets->target_deltas[k]);
    if (decoder) {
      decoder->decode(static_cast<int>(f), corrective.data());
      const std::vector<uint32_t>& index = clip.correctives->vertices;
      for (size_t c = 0; c < index.size(); ++c)
        for (size_t a = 0; a < 3; ++a) positions[size_t{index[c]} * 3 + a] += static_cast<double>(corrective[c * 3 + a]);
    }
    for (size_t i = 0; i < positions.size(); ++i) sample[i] = static_cast<float>(positions[i]);
    pc2.add_sample(sample.data());
  }
  pc2.commit();

  if (!args.has("quiet")) {
    const char* what = portable ? (portable_targets ? "the glTF morph targets (shapes + portable correctives)"
                                                    : "the glTF morph targets (the clip has no portable correctives)")
                       : no_correctives ? "blendshapes only"
                       : exact          ? "blendshapes + exact correctives"
                                        : "blendshapes (the clip has no correctives)";
    std::printf("%s: %zu frames from %d, %zu vertices, node %s: %s%s%s\n", out_path.c_str(), frames, clip.start_frame,
                vertices, clip.node_name.c_str(), what, exact ? ", codec " : "",
                exact ? clip.correctives->codec.c_str() : "");
  }
  return 0;
}

}  // namespace oris::cli
