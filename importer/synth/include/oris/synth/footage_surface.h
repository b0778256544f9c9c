// The face as the footage paints it (render/footage_renderer.h): each rendered triangle's material from
// its label, the eyes found in the neutral, and the stipple an artist paints before a shoot: a dark dot of
// 2 mm diameter centred on every marker's skin point, about 20% extra dots that no marker names (placed
// among the markers, never closer than 4 mm to another dot), and a few faint smudges. Everything is in the
// neutral's surface, so it moves, stretches and hides with the skin. Rig units. Deterministic for a seed;
// pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "oris/render/footage_renderer.h"
#include "oris/synth/synthesize.h"

namespace oris::synth {

inline constexpr double kDotDiameterMm = 2.0;
inline constexpr double kExtraDotFraction = 0.2;  // extra dots per marker
inline constexpr int kSmudgeCount = 6;

// The paint: scene.markers' dots first (in order), then the extra dots, then the smudges.
struct Stipple {
  std::vector<render::PaintSpot> spots;
  int marker_dots = 0, extra_dots = 0, smudges = 0;
};

Stipple paint_stipple(const SynthScene& scene, std::uint64_t seed);

// The surface of scene's rendered triangles with `stipple` painted on it.
render::FootageSurface footage_surface(const SynthScene& scene, const Stipple& stipple, std::uint64_t seed);

}  // namespace oris::synth
