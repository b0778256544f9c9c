#include "oris/render/overlay.h"

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace oris::render {

namespace {

// `color` over the pixel with `coverage` in [0, 1].
void blend(RgbaImage& image, int x, int y, Rgba8 color, double coverage) {
  const double a = std::clamp(coverage, 0.0, 1.0) * color.a / 255.0;
  if (a <= 0.0) return;
  std::uint8_t* p = image.at(x, y);
  const double da = p[3] / 255.0, out_a = a + da * (1.0 - a);
  const std::uint8_t src[3] = {color.r, color.g, color.b};
  for (int c = 0; c < 3; ++c)
    p[c] = static_cast<std::uint8_t>(std::lround((src[c] * a + p[c] * da * (1.0 - a)) / std::max(out_a, 1e-12)));
  p[3] = static_cast<std::uint8_t>(std::lround(255.0 * out_a));
}

// Coverage of the pixels in a clipped box, each shape's coverage combined by max so that overlapping
// pieces of one shape blend once.
struct CoverageBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixel range [x0, x1) x [y0, y1)
  std::vector<float> coverage;

  CoverageBox(const RgbaImage& image, double min_x, double min_y, double max_x, double max_y) {
    x0 = std::clamp(static_cast<int>(std::floor(min_x)), 0, image.width);
    y0 = std::clamp(static_cast<int>(std::floor(min_y)), 0, image.height);
    x1 = std::clamp(static_cast<int>(std::ceil(max_x)) + 1, 0, image.width);
    y1 = std::clamp(static_cast<int>(std::ceil(max_y)) + 1, 0, image.height);
    coverage.assign(static_cast<size_t>(std::max(0, x1 - x0)) * std::max(0, y1 - y0), 0.0f);
  }
  bool empty() const { return coverage.empty(); }
  void cover(int x, int y, double c) {
    if (x < x0 || y < y0 || x >= x1 || y >= y1 || c <= 0.0) return;
    float& slot = coverage[static_cast<size_t>(y - y0) * (x1 - x0) + (x - x0)];
    slot = std::max(slot, static_cast<float>(std::min(c, 1.0)));
  }
  void blend_into(RgbaImage& image, Rgba8 color) const {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) blend(image, x, y, color, coverage[static_cast<size_t>(y - y0) * (x1 - x0) + (x - x0)]);
  }
};

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Covers the pixels within `half_width` of segment ab; anti-aliased over one pixel.
void cover_segment(CoverageBox& box, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width) {
  const double reach = half_width + 1.0;
  const int xa = std::max(box.x0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
  const int xb = std::min(box.x1 - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
  const int ya = std::max(box.y0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
  const int yb = std::min(box.y1 - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double d = distance_to_segment(Eigen::Vector2d(x + 0.5, y + 0.5), a, b);
      box.cover(x, y, half_width + 0.5 - d);
    }
}

bool finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// Exact area coverage of the rectangle [x0, x1) x [y0, y1) in each pixel it touches.
void cover_rect(CoverageBox& box, double x0, double y0, double x1, double y1) {
  for (int y = static_cast<int>(std::floor(y0)); y < static_cast<int>(std::ceil(y1)); ++y)
    for (int x = static_cast<int>(std::floor(x0)); x < static_cast<int>(std::ceil(x1)); ++x) {
      const double cx = std::min<double>(x + 1, x1) - std::max<double>(x, x0);
      const double cy = std::min<double>(y + 1, y1) - std::max<double>(y, y0);
      if (cx > 0 && cy > 0) box.cover(x, y, cx * cy);
    }
}

}  // namespace

void draw_disc(RgbaImage& image, const Eigen::Vector2d& centre, double radius, Rgba8 color) {
  if (!finite(centre) || !(radius > 0.0)) return;
  CoverageBox box(image, centre.x() - radius - 1, centre.y() - radius - 1, centre.x() + radius + 1,
                  centre.y() + radius + 1);
  if (box.empty()) return;
  cover_segment(box, centre, centre, radius);
  box.blend_into(image, color);
}

void draw_polyline(RgbaImage& image, const std::vector<Eigen::Vector2d>& points, double width, Rgba8 color,
                   bool closed) {
  std::vector<Eigen::Vector2d> pts;
  for (const Eigen::Vector2d& p : points)
    if (finite(p)) pts.push_back(p);
  if (pts.empty() || !(width > 0.0)) return;
  const double half = 0.5 * width;
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const Eigen::Vector2d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CoverageBox box(image, lo.x() - half - 1, lo.y() - half - 1, hi.x() + half + 1, hi.y() + half + 1);
  if (box.empty()) return;
  if (pts.size() == 1) cover_segment(box, pts[0], pts[0], half);
  for (size_t i = 0; i + 1 < pts.size(); ++i) cover_segment(box, pts[i], pts[i + 1], half);
  if (closed && pts.size() > 2) cover_segment(box, pts.back(), pts.front(), half);
  box.blend_into(image, color);
}

void fill_rect(RgbaImage& image, const Eigen::Vector2d& min, const Eigen::Vector2d& max, Rgba8 color) {
  if (!finite(min) || !finite(max) || !(max.x() > min.x()) || !(max.y() > min.y())) return;
  CoverageBox box(image, min.x(), min.y(), max.x(), max.y());
  if (box.empty()) return;
  cover_rect(box, min.x(), min.y(), max.x(), max.y());
  box.blend_into(image, color);
}

double text_width(const std::string& text, double scale) {
  std::vector<char> copy(text.begin(), text.end());
  copy.push_back('\0');
  return stb_easy_font_width(copy.data()) * scale;
}

double draw_text(RgbaImage& image, const Eigen::Vector2d& top_left, const std::string& text, double scale,
                 Rgba8 color) {
  if (text.empty() || !(scale > 0.0)) return 0.0;
  // stb_easy_font emits quads of 4 vertices {x, y, z, rgba}: 16 bytes each, ~270 bytes per character.
  std::vector<char> text_copy(text.begin(), text.end());
  text_copy.push_back('\0');
  std::vector<float> vertices((text.size() + 1) * 300);
  const int quads = stb_easy_font_print(0.0f, 0.0f, text_copy.data(), nullptr, vertices.data(),
                                        static_cast<int>(vertices.size() * sizeof(float)));
  const double width = stb_easy_font_width(text_copy.data()) * scale;
  const double height = stb_easy_font_height(text_copy.data()) * scale;
  CoverageBox box(image, top_left.x() - 1, top_left.y() - 1, top_left.x() + width + 1, top_left.y() + height + 1);
  if (box.empty()) return width;
  for (int q = 0; q < quads; ++q) {
    const float* v = vertices.data() + static_cast<size_t>(q) * 16;  // 4 vertices x 4 floats
    double qx0 = v[0], qy0 = v[1], qx1 = v[0], qy1 = v[1];
    for (int c = 1; c < 4; ++c) {
      qx0 = std::min<double>(qx0, v[c * 4]);
      qx1 = std::max<double>(qx1, v[c * 4]);
      qy0 = std::min<double>(qy0, v[c * 4 + 1]);
      qy1 = std::max<double>(qy1, v[c * 4 + 1]);
    }
    qx0 = top_left.x() + qx0 * scale;
    qx1 = top_left.x() + qx1 * scale;
    qy0 = top_left.y() + qy0 * scale;
    qy1 = top_left.y() + qy1 * scale;
    cover_rect(box, qx0, qy0, qx1, qy1);
  }
  box.blend_into(image, color);
  return width;
}

}  // namespace oris::render
