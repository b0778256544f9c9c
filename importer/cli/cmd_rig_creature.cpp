// `oris rig creature RIG.glb --preset wide-mouth --out CREATURE.glb`: a deterministic creature resculpted
// from the actor's neutral (same topology: the mouth about 1.6x wider, a snout), every actor blendshape
// deformation-transferred onto it, written as a rig .glb with its rig description beside it (the actor's
// annotation carries over: same vertex indices).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

namespace {

// NAME.glb -> NAME.rig.json in the same folder (any other extension is replaced the same way).
std::string rig_description_beside(const std::string& glb) {
  fs::path p(glb);
  p.replace_extension(".rig.json");
  return p.string();
}

}  // namespace

int run_rig_creature(int argc, char** argv) {
  ArgParser args("oris rig creature",
                 "Resculpts a creature from the actor's neutral (same topology) and deformation-transfers every "
                 "actor blendshape onto it.");
  args.positional("RIG.glb", "the actor's glTF rig (neutral + morph targets)");
  args.option("preset", "wide-mouth", "which creature to sculpt", true);
  args.option("out", "CREATURE.glb", "the creature rig to write", true);
  args.option("rig-description", "RIG.rig.json", "the actor's rig description (default: beside RIG.glb)");
  args.option("out-rig-description", "CREATURE.rig.json", "the creature's rig description (default: beside --out)");
  args.option("mouth-ratio", "R", "creature / actor mouth-corner distance, in [1, 2]", false, "1.6");
  args.option("mesh-name", "NAME", "the actor mesh when the file has several (default: the description's)");
  args.flag("quiet", "no progress bar");
  if (!args.parse(argc, argv)) return 0;

  const std::string rig_path = args.get("RIG.glb"), preset = args.get("preset"), out = args.get("out");
  if (preset != "wide-mouth") throw UsageError("oris rig creature: --preset expects wide-mouth, got '" + preset + "'");
  const double mouth_ratio = args.get_double("mouth-ratio");
  if (!(mouth_ratio >= 1.0 && mouth_ratio <= 2.0))
    throw UsageError("oris rig creature: --mouth-ratio expects a number in [1, 2], got " + args.get("mouth-ratio"));
  const std::string desc_path =
      args.get("rig-description").empty() ? rig_description_beside(rig_path) : args.get("rig-description");
  const std::string out_desc =
      args.get("out-rig-description").empty() ? rig_description_beside(out) : args.get("out-rig-description");
  CommandFiles files("oris rig creature");
  files.input("RIG.glb", rig_path);
  files.input(args.get("rig-description").empty() ? "the actor's rig description" : "--rig-description", desc_path);
  files.output("--out", out);
  files.output(args.get("out-rig-description").empty() ? "the creature's rig description" : "--out-rig-description",
               out_desc);
  files.check();

  const RigDescription actor_desc = read_rig_description(desc_path);
  const std::string mesh_name = args.get("mesh-name").empty() ? actor_desc.mesh_name : args.get("mesh-name");
  const BlendshapeRig actor = load_rig_gltf(rig_path, mesh_name);
  validate_rig_description(actor_desc, actor, desc_path);

  WideMouthOptions options;
  options.mouth_ratio = mouth_ratio;
  const CreatureSculpt sculpt = sculpt_wide_mouth(actor.neutral, actor_desc, desc_path, options);
  BlendshapeRig creature;
  {
    Progress progress("deformation transfer", actor.shape_count(), args.has("quiet"));
    creature =
        transfer_blendshapes(actor, sculpt.neutral, actor_desc.fixed_vertices, [&](int, int) { progress.advance(); });
  }
  // Displacements below float32's resolution of the positions (1e-7 of the mesh's size) are rounding
  // noise of the solve: written as zero, so the targets stay as sparse as the actor's.
  const double noise = 1e-7 * (actor.neutral.colwise().maxCoeff() - actor.neutral.colwise().minCoeff()).norm();
  for (size_t s = 0; s < creature.deltas.size(); ++s) {
    Vertices& delta = creature.deltas[s];
    if (!delta.allFinite())
      throw InputError(rig_path, "shapes[" + creature.shape_names[s] + "]",
                       "expected finite actor deltas (the transferred shape is not finite)");
    for (Eigen::Index v = 0; v < delta.rows(); ++v)
      if (delta.row(v).norm() < noise) delta.row(v).setZero();
  }

  // The creature's description: the actor's annotation on the same vertices, corneas moved with the warp.
  RigDescription creature_desc = actor_desc;
  creature_desc.mesh = fs::relative(fs::absolute(out), fs::absolute(out_desc).parent_path()).generic_string();
  creature_desc.mesh_name = "creature";
  for (auto& [side, cornea] : creature_desc.eyes) cornea.center = sculpt.warp.apply(cornea.center);
  validate_rig_description(creature_desc, creature, out_desc);

  save_rig_glb(creature, out, creature_desc.mesh_name);
  write_rig_description(creature_desc, out_desc);
  files.commit();

  const double mm = 1000.0 * actor.unit_m;
  double largest_actor = 0.0, largest_creature = 0.0;  // rig units
  for (size_t s = 0; s < creature.deltas.size(); ++s) {
    largest_actor = std::max(largest_actor, actor.deltas[s].rowwise().norm().maxCoeff());
    largest_creature = std::max(largest_creature, creature.deltas[s].rowwise().norm().maxCoeff());
  }
  std::printf("%s: %d vertices, %d shapes deformation-transferred (%zu fixed-border anchors); description %s\n",
              out.c_str(), creature.vertex_count(), creature.shape_count(), actor_desc.fixed_vertices.size(),
              out_desc.c_str());
  std::printf("mouth corners (lip candidate %d, vertices %d and %d): actor %.2f mm, creature %.2f mm, ratio %.4f\n",
              sculpt.actor_mouth.candidate, sculpt.actor_mouth.minus_x, sculpt.actor_mouth.plus_x,
              sculpt.actor_mouth.distance * mm, mouth_corner_distance(creature.neutral, sculpt.actor_mouth) * mm,
              sculpt.mouth_ratio);
  std::printf("snout: up to %.2f mm forward; largest shape displacement: actor %.2f mm, creature %.2f mm\n",
              sculpt.warp.snout_forward * mm, largest_actor * mm, largest_creature * mm);
  return 0;
}

}  // namespace oris::cli
