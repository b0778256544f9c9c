// Baking animator overrides (oris/overrides.h) into a performance clip (oris/gltf/clip.h), so that any
// player, the oris runtime or a glTF viewer that knows no extension, plays the edited performance with no
// overrides file: `oris-viewer CLIP.glb --overrides O.json --bake OUT.glb` (samples/viewer).
//
// For every node the weights become the ones the runtime plays after the overrides: the overrides
// compiled for the node by runtime::compile_overrides (the clip's frame range, every node's name) and
// applied by runtime::ApplyOverridesJob at each sample's capture frame, exactly what Player does at the
// sample times. corrective_amount scales the correctives: the exact ones are stored as raw float32
// (decoded, times the amount) when the amount is not 1, the portable targets' deltas are scaled by it.
// The baked clip played with no overrides therefore matches `oris bake --overrides O.json` on the
// original (up to float rounding of the scaled corrective).
#pragma once

#include <string>

#include "oris/gltf/clip.h"
#include "oris/overrides.h"

namespace oris {

// Applies `overrides` to `clip` in place. Throws InputError naming `overrides_path` when they do not
// apply to the clip (an unknown node or target, a bad value: runtime::compile_overrides's message) and
// naming `clip_path` when its correctives cannot be decoded.
void bake_overrides_into_clip(gltf::Clip& clip, const Overrides& overrides, const std::string& overrides_path,
                              const std::string& clip_path);

// Reads CLIP.glb (every node), bakes `overrides` into it and writes OUT.glb atomically (no partial file).
// Throws InputError naming the file at fault.
void write_clip_with_overrides(const std::string& clip_path, const Overrides& overrides,
                               const std::string& overrides_path, const std::string& out_path);

}  // namespace oris
