#include "error_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "oris/render/overlay.h"
#include "oris/render/png.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

using render::Rgba8;

// A "nice" axis step (1, 2 or 5 x 10^k) giving about `ticks` ticks up to `top`.
double nice_step(double top, int ticks) {
  const double raw = top / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * magnitude) return m * magnitude;
  return 10.0 * magnitude;
}

std::string format_mm(double v) {
  char text[32];
  std::snprintf(text, sizeof text, v < 0.1 ? "%.3f" : (v < 10 ? "%.2f" : "%.1f"), v);
  return text;
}

}  // namespace

void write_error_plot(const VertexErrorReport& report, const std::string& path) {
  const int width = 1400, height = 560;
  const double left = 80, right = width - 330, top = 50, bottom = height - 60;  // plot area, pixels
  render::RgbaImage image(width, height, {250, 250, 248, 255});
  const Rgba8 ink{40, 40, 48, 255}, grid{215, 215, 215, 255};
  const Rgba8 palette[] = {{31, 119, 180, 255}, {214, 39, 40, 255},  {44, 160, 44, 255},
                           {148, 103, 189, 255}, {255, 127, 14, 255}, {23, 190, 207, 255}};

  double y_max = 0.0;
  for (const RegionError& r : report.regions)
    for (const ErrorStats& s : r.frames) y_max = std::max(y_max, s.max_mm);
  if (y_max <= 0.0) y_max = 1.0;
  const double step = nice_step(y_max, 5);
  y_max = std::ceil(y_max / step) * step;
  const size_t n = report.frames.size();
  auto px = [&](size_t f) { return left + (n > 1 ? (right - left) * static_cast<double>(f) / (n - 1) : 0.0); };
  auto py = [&](double mm) { return bottom - (bottom - top) * mm / y_max; };

  for (double v = 0.0; v <= y_max + 1e-9; v += step) {
    render::draw_polyline(image, {{left, py(v)}, {right, py(v)}}, 1.0, grid);
    const std::string label = format_mm(v);
    render::draw_text(image, {left - 10 - 7.0 * label.size(), py(v) - 6}, label, 1.6, ink);
  }
  render::draw_polyline(image, {{left, top}, {left, bottom}, {right, bottom}}, 1.5, ink);
  if (n > 0) {
    const size_t ticks = std::min<size_t>(n, 8);
    for (size_t t = 0; t < ticks; ++t) {
      const size_t f = ticks > 1 ? t * (n - 1) / (ticks - 1) : 0;
      const std::string label = std::to_string(report.frames[f]);
      render::draw_polyline(image, {{px(f), bottom}, {px(f), bottom + 5}}, 1.0, ink);
      render::draw_text(image, {px(f) - 3.5 * label.size(), bottom + 10}, label, 1.6, ink);
    }
  }
  render::draw_text(image, {left, 14}, "vertex error per frame (mm): thick = mean, thin = max", 2.0, ink);
  render::draw_text(image, {(left + right) / 2 - 30, height - 26}, "frame", 1.8, ink);

  double legend_y = top;
  render::draw_text(image, {right + 24, legend_y}, "region   mean / p99 / max mm", 1.6, ink);
  legend_y += 26;
  for (size_t i = 0; i < report.regions.size(); ++i) {
    const RegionError& r = report.regions[i];
    Rgba8 color = palette[i % std::size(palette)];
    Rgba8 light = color;
    light.a = 110;
    std::vector<Eigen::Vector2d> mean_line, max_line;
    for (size_t f = 0; f < r.frames.size(); ++f) {
      mean_line.emplace_back(px(f), py(r.frames[f].mean_mm));
      max_line.emplace_back(px(f), py(r.frames[f].max_mm));
    }
    render::draw_polyline(image, max_line, 1.0, light);
    render::draw_polyline(image, mean_line, 2.5, color);
    render::draw_polyline(image, {{right + 24, legend_y + 6}, {right + 50, legend_y + 6}}, 3.0, color);
    const std::string text = r.region + "  " + format_mm(r.overall.mean_mm) + " / " + format_mm(r.overall.p99_mm) +
                             " / " + format_mm(r.overall.max_mm);
    render::draw_text(image, {right + 58, legend_y}, text, 1.6, ink);
    legend_y += 20;
    const std::string worst = "   worst: vertex " + std::to_string(r.worst_vertex) + " at " + std::to_string(r.worst_frame);
    render::draw_text(image, {right + 58, legend_y}, worst, 1.4, {110, 110, 110, 255});
    legend_y += 26;
  }
  render::write_png(image, path);
}

}  // namespace oris::cli
