// Retargeting a performance clip onto a creature of the same topology (paper section 5.1): the clip's
// actor node (runtime/gltf clip.h) becomes a "creature" node: shapes from the creature rig by name, else
// deformation-transferred (deformation_transfer.h); the actor's weights copied; per frame i the corrective
// transfer(B_i + dV_i) - transfer(B_i) (B_i the actor's blendshape pose, dV_i its exact corrective) plus
// the lip-sync dV when on, kept on the vertices some frame moves by more than the threshold. Units:
// metres; the result's correctives are raw (the caller compresses them, clip_corrective_encoding.h).
// Threads: options.threads workers inside, the result independent of their number. Errors: InputError
// naming the file at fault. docs/retarget.md, "Retargeting a clip".
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/retarget/lip_sync_deformer.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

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

}  // namespace oris::importer
