// 2D overlays drawn onto an RgbaImage in pixel coordinates (spec/formats.md: origin at the top-left
// corner, y down, pixel centres at +0.5): anti-aliased discs and polylines, and a small bitmap font.
// Colours blend "over" the image with their alpha times the shape's coverage of each pixel centre.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "oris/render/image.h"

namespace oris::render {

// A filled disc of `radius` pixels.
void draw_disc(RgbaImage& image, const Eigen::Vector2d& centre, double radius, Rgba8 color);

// A polyline `width` pixels thick (round joins and caps), each pixel blended once. closed: also joins
// the last point to the first.
void draw_polyline(RgbaImage& image, const std::vector<Eigen::Vector2d>& points, double width, Rgba8 color,
                   bool closed = false);

// A filled axis-aligned rectangle [min, max) in pixels, anti-aliased by area coverage.
void fill_rect(RgbaImage& image, const Eigen::Vector2d& min, const Eigen::Vector2d& max, Rgba8 color);

// Text in stb_easy_font's bitmap font, its top-left corner at `top_left`, each font pixel `scale`
// image pixels (font line height: about 12 * scale pixels). Returns the text's width in pixels.
double draw_text(RgbaImage& image, const Eigen::Vector2d& top_left, const std::string& text, double scale,
                 Rgba8 color);

// The width of `text` drawn at `scale`, pixels.
double text_width(const std::string& text, double scale);

}  // namespace oris::render
