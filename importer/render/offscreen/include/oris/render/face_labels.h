// The labels of the synthetic capture's label buffer: which part of the face each pixel shows.
// 0 is the background (no surface). The renderer itself accepts any uint8 per triangle.
#pragma once

#include <cstdint>

namespace oris::render {

enum class FaceLabel : std::uint8_t {
  background = 0,
  skin = 1,
  upper_lip = 2,
  lower_lip = 3,
  upper_lid = 4,
  lower_lid = 5,
  eyeball = 6,
  mouth_interior = 7,
  teeth = 8,
};

constexpr std::uint8_t label_value(FaceLabel label) { return static_cast<std::uint8_t>(label); }

}  // namespace oris::render
