// Animator overrides (oris/overrides.h) compiled against one node of a clip into the flat list the
// ApplyOverridesJob applies: target names resolved to indices, the layers that do not apply to the node
// dropped, the rest flattened in order (layer by layer), so each override acts on the weight left by
// the ones before it:
//   replace  w' = lerp(w, value, a)     add   w' = w + a * value
//   multiply w' = lerp(w, w * value, a) mute  w' = lerp(w, 0, a)     a = amount x ramp(frame)
//
// The fade ramp, at the capture frame f (fractional between samples), for frames [f0, f1] (inclusive;
// absent: the clip's first and last frame) and fade [in, out] (frames, >= 0):
//   ramp(f) = clamp(min((f - (f0 - 1)) / (in + 1), ((f1 + 1) - f) / (out + 1)), 0, 1)
// so on whole frames it is 0 outside [f0, f1], (j + 1) / (in + 1) on the j-th frame of the fade in
// (j = 0 .. in - 1), 1 from f0 + in to f1 - out, and (j + 1) / (out + 1) on the j-th frame before f1
// going out: `in` frames with a partial override, then the full one. Between frames it is linear (a
// clip baked with the override and played with LINEAR weights ramps the same way), so an override
// with no fade still eases over the one frame interval around its ends at fractional times. With no
// frames and no fade an override applies at `amount` everywhere.
// compile_overrides allocates and reports a bad override by returning false with a message; the result
// is plain data that any number of ApplyOverridesJobs read at once. C++17, standard library only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oris/overrides.h"
#include "oris/runtime/clip.h"

namespace oris::runtime {

struct CompiledOverride {
  uint32_t target = 0;  // index into the node's targets
  OverrideMode mode = OverrideMode::kReplace;
  double value = 0, amount = 1;
  bool ramped = false;                 // false: a = amount at every frame
  double first_frame = 0, last_frame = 0;  // f0, f1: capture frames, inclusive
  double fade_in = 0, fade_out = 0;    // frames
};

struct CompiledOverrides {
  std::vector<CompiledOverride> overrides;  // in application order
  double corrective_amount = 1.0;           // 0 .. 1, scales the correctives
  size_t target_count = 0;                  // #T of the node compiled against
};

// Compiles `overrides` for the node called `node_name`: layers whose node is empty or `node_name`
// apply. Every layer's node must be empty or one of `node_names`, every applying override's target
// one of `target_names`; values and amounts finite, fades >= 0, frames first <= last,
// corrective_amount in [0, 1]. [first_frame, last_frame] is the clip's frame range (frames absent).
// On a problem returns false, leaves *out unchanged and sets *error naming it:
// "layers[0] (extra blink).overrides[2]: unknown target \"mouthSmile_X\" on node actor".
// Allocates (once, here); the job does not.
bool compile_overrides(const Overrides& overrides, const std::string& node_name,
                       const std::vector<std::string>& node_names, const std::vector<std::string>& target_names,
                       int first_frame, int last_frame, CompiledOverrides* out, std::string* error);

// The same against node `node` of `clip` (its targets, the clip's nodes and frame range).
bool compile_overrides(const Overrides& overrides, const Clip& clip, size_t node, CompiledOverrides* out,
                       std::string* error);

}  // namespace oris::runtime
