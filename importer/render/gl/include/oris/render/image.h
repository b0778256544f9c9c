// Images the renderer returns. All are top-row-first (row 0 is the top of the picture, y down), the
// pixel convention of spec/formats.md: pixel (x, y) covers [x, x+1) x [y, y+1), centre (x+0.5, y+0.5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace oris::render {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

// height x width x 4 bytes, straight (not premultiplied) alpha.
struct RgbaImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;

  RgbaImage() = default;
  RgbaImage(int w, int h, Rgba8 fill = {0, 0, 0, 255});
  std::uint8_t* at(int x, int y) { return pixels.data() + (static_cast<size_t>(y) * width + x) * 4; }
  const std::uint8_t* at(int x, int y) const { return pixels.data() + (static_cast<size_t>(y) * width + x) * 4; }
  Rgba8 pixel(int x, int y) const {
    const std::uint8_t* p = at(x, y);
    return {p[0], p[1], p[2], p[3]};
  }
};

// height x width labels, one uint8 per pixel (0: background).
struct LabelImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> labels;
  std::uint8_t at(int x, int y) const { return labels[static_cast<size_t>(y) * width + x]; }
};

// height x width camera-space depths: distance along the optical axis, rig units; +inf where no
// surface was rasterized.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;
  float at(int x, int y) const { return depth[static_cast<size_t>(y) * width + x]; }
  static constexpr float empty() { return std::numeric_limits<float>::infinity(); }
};

// Box-filters `image` by an integer `factor` (its width and height must be multiples of it): each
// output pixel is the mean of factor x factor input pixels. Used by supersampling.
RgbaImage downsample_box(const RgbaImage& image, int factor);

}  // namespace oris::render
