// Baking animator overrides (oris/overrides.h) into a performance clip (oris/gltf/clip.h), so any player
// (the oris runtime, a glTF viewer that knows no extension) plays the edited performance with no
// overrides file: `oris-viewer CLIP.glb --overrides O.json --bake OUT.glb`. Every node's weights become
// what runtime::ApplyOverridesJob gives at each sample's frame (as Player plays them); corrective_amount
// scales the exact correctives (stored raw when it is not 1) and the portable targets' deltas. So the
// baked clip matches `oris bake --overrides O.json` on the original, up to float rounding of the scaled
// corrective. Units: metres. Errors: InputError naming the overrides file or the clip.
#pragma once

#include <string>

#include "oris/gltf/clip.h"
#include "oris/overrides.h"

namespace oris::importer {

// Applies `overrides` to `clip` in place. Throws InputError naming `overrides_path` when they do not
// apply to the clip (an unknown node or target, a bad value: runtime::compile_overrides's message) and
// naming `clip_path` when its correctives cannot be decoded.
void bake_overrides_into_clip(gltf::Clip& clip, const Overrides& overrides, const std::string& overrides_path,
                              const std::string& clip_path);

// Reads CLIP.glb (every node), bakes `overrides` into it and writes OUT.glb atomically (no partial file).
// Throws InputError naming the file at fault.
void write_clip_with_overrides(const std::string& clip_path, const Overrides& overrides,
                               const std::string& overrides_path, const std::string& out_path);

}  // namespace oris::importer
