// The animator overrides of the golden pictures (tests/golden: the render tests and the viewer's): jaw
// held open over frames 114..123 faded in over 3 frames, the left blink muted, a sneer added, the
// corrective at half strength; one layer called `layer_name`.
#pragma once

#include <array>
#include <string>

#include "oris/overrides.h"

namespace oris::test {

inline Overrides golden_overrides(const std::string& layer_name) {
  Overrides o;
  o.corrective_amount = 0.5;
  OverrideLayer layer;
  layer.name = layer_name;
  WeightOverride jaw;
  jaw.target = "jawOpen";
  jaw.value = 1.0;
  jaw.frames = std::array<int, 2>{114, 123};
  jaw.fade = {3, 0};
  WeightOverride blink;
  blink.target = "eyeBlink_L";
  blink.mode = OverrideMode::kMute;
  WeightOverride sneer;
  sneer.target = "noseSneer_L";
  sneer.mode = OverrideMode::kAdd;
  sneer.value = 0.8;
  layer.overrides = {jaw, blink, sneer};
  o.layers.push_back(layer);
  return o;
}

}  // namespace oris::test
