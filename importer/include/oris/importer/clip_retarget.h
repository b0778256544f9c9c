// Retargeting a performance clip onto a creature (issue 7, paper section 5.1): the actor node of a clip
// (runtime/gltf clip.h) becomes a "creature" node of the same clip:
//   - shapes: each actor target, by name, from the creature rig when it has a target of that name (an
//     artist's edit wins; `oris rig creature` writes exactly the transferred shapes), else deformation-
//     transferred onto the creature neutral (deformation_transfer.h);
//   - weights: the actor's, copied (parallel rigs);
//   - correctives, per frame i, with B_i = A0 + sum_k w_ik D_k the actor's blendshape pose and dV_i the
//     actor's exact corrective (decoded):
//       creature dV_i = transfer(B_i + dV_i) - transfer(B_i)   [+ the lip-sync deformer's dV, when on]
//     with the one factored system (threads across frames), kept on the vertices where some frame's
//     |dV| exceeds `corrective_vertex_threshold_m` (elsewhere it is below that everywhere: dropped).
// The result's correctives are raw (frame_count x #C x 3 floats, metres): the caller compresses them
// like the actor's (importer/cli/clip_corrective_encoding.h). Everything in metres.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"
#include "oris/importer/blendshape_rig.h"
#include "oris/importer/lip_sync_deformer.h"
#include "oris/importer/rig_description.h"

namespace oris {

struct ClipRetargetOptions {
  int threads = 1;  // worker threads across shapes and frames (the result does not depend on it)
  // A creature vertex carries a corrective when its |dV| exceeds this in some frame, metres (>= 0).
  double corrective_vertex_threshold_m = 5e-6;
  // The actor's rig description (same vertex indices as the creature): its fixed_vertices anchor the
  // transfer (held at the actor's displacement: zero on a border the shapes leave alone) and the
  // lip-sync deformer reads its lip contours. Null: no anchors but one per connected component.
  const RigDescription* actor_description = nullptr;
  bool lip_sync = false;  // needs actor_description
  LipSyncOptions lip;
  std::vector<LipEndPoints> lip_end_points;  // per-frame overrides, capture frame numbers
  std::function<void(int done, int total)> on_frame;  // progress, called from worker threads (serialized)
};

struct ClipRetargetResult {
  gltf::ClipNode creature;  // node_name "creature"; raw correctives (codec "raw") or none
  int shapes_from_creature = 0, shapes_transferred = 0;
  double largest_corrective_mm = 0;  // the largest creature corrective displacement, any vertex, any frame
  double largest_lip_mm = 0;         // the largest lip-sync dV, any vertex, any frame (0 without it)
  double factor_s = 0, shapes_s = 0, correctives_s = 0;  // wall times of the three steps
};

// `actor` is the clip's first node (its timing and weights are used); `creature` the creature rig (rig
// units, creature.unit_m metres per unit), sharing the actor's topology: else InputError naming both
// files (require_shared_topology). Throws InputError on an anchor outside the mesh, lip sync without a
// description, or a transfer that is not finite.
ClipRetargetResult retarget_clip(const gltf::Clip& actor, const BlendshapeRig& creature, const std::string& actor_file,
                                 const std::string& creature_file, const ClipRetargetOptions& options = {});

}  // namespace oris
