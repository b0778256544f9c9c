// Mirroring animator overrides between the face's sides: a target named X_L has its mirror X_R and
// X_R has X_L; a name without the _L / _R suffix (jawOpen) is its own mirror. Pure functions of plain
// values (any thread; they allocate, never fail). C++17, standard library only.
#pragma once

#include <string>

#include "oris/overrides.h"

namespace oris::runtime {

// "eyeBlink_L" -> "eyeBlink_R", "eyeBlink_R" -> "eyeBlink_L", "jawOpen" -> "jawOpen".
std::string mirrored_target_name(const std::string& target);

// The same override on the mirrored target.
WeightOverride mirrored(const WeightOverride& o);

// The layer as seen in a mirror: every override on its mirrored target, in the same order.
OverrideLayer mirror_layer(const OverrideLayer& layer);

// The layer with each override on X_L (X_R) followed by the same override on X_R (X_L), unless the
// layer already overrides that target; overrides on unsided targets are kept once.
OverrideLayer symmetrize_layer(const OverrideLayer& layer);

}  // namespace oris::runtime
