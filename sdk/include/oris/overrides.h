// Overrides: the `oris.overrides` JSON (spec/formats.md "Animator overrides"), an animator's layered
// edits of solved blendshape weights, as plain values (the importer reads and writes them,
// overrides_io.h; the runtime compiles them, runtime/compiled_overrides.h). Layers apply in order,
// each override to the weight left by the ones before it:
//   replace  w' = lerp(w, value, a)     add   w' = w + a * value
//   multiply w' = lerp(w, w * value, a) mute  w' = lerp(w, 0, a)
// where a = amount times the fade ramp (runtime/compiled_overrides.h defines the ramp's shape).
// C++17, standard library only.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace oris {

enum class OverrideMode { kReplace, kAdd, kMultiply, kMute };

// "replace", "add", "multiply", "mute".
const char* override_mode_name(OverrideMode mode);

struct WeightOverride {
  std::string target;  // a blendshape (morph target) name
  OverrideMode mode = OverrideMode::kReplace;
  double value = 0.0;                        // replacement, addend or factor; unused by mute
  double amount = 1.0;                       // a, before the fade ramp
  std::optional<std::array<int, 2>> frames;  // first and last frame, inclusive; absent: the whole clip
  std::array<int, 2> fade{0, 0};             // frames to ramp in and out, >= 0
};

struct OverrideLayer {
  std::string name;
  std::string node;  // "actor", "creature", ...; empty: every node
  std::vector<WeightOverride> overrides;
};

struct Overrides {
  double corrective_amount = 1.0;  // scales the correctives
  std::vector<OverrideLayer> layers;
};

}  // namespace oris
