#include "oris/render/image.h"

#include <cmath>
#include <stdexcept>

namespace oris::render {

RgbaImage::RgbaImage(int w, int h, Rgba8 fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("RgbaImage: expected a non-negative size");
  pixels.resize(static_cast<size_t>(w) * h * 4);
  for (size_t i = 0; i < pixels.size(); i += 4) {
    pixels[i] = fill.r;
    pixels[i + 1] = fill.g;
    pixels[i + 2] = fill.b;
    pixels[i + 3] = fill.a;
  }
}

RgbaImage downsample_box(const RgbaImage& image, int factor) {
  if (factor < 1 || image.width % factor != 0 || image.height % factor != 0)
    throw std::invalid_argument("downsample_box: expected a factor >= 1 dividing the image size");
  if (factor == 1) return image;
  RgbaImage out(image.width / factor, image.height / factor);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      // Mean of premultiplied colour, so a transparent background does not darken edges.
      double r = 0, g = 0, b = 0, a = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* p = image.at(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx, p += 4) {
          r += p[0] * p[3];
          g += p[1] * p[3];
          b += p[2] * p[3];
          a += p[3];
        }
      }
      std::uint8_t* q = out.at(x, y);
      const double n = static_cast<double>(factor) * factor;
      q[0] = a > 0 ? static_cast<std::uint8_t>(std::lround(r / a)) : 0;
      q[1] = a > 0 ? static_cast<std::uint8_t>(std::lround(g / a)) : 0;
      q[2] = a > 0 ? static_cast<std::uint8_t>(std::lround(b / a)) : 0;
      q[3] = static_cast<std::uint8_t>(std::lround(a / n));
    }
  }
  return out;
}

}  // namespace oris::render
