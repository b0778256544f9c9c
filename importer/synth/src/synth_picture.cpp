#include "oris/synth/synth_picture.h"

#include "oris/render/overlay.h"
#include "oris/synth/synth_camera.h"

using namespace oris::importer;

namespace oris::synth {

namespace {

render::Rgba8 contour_color(const std::string& contour) {
  if (contour == "lip_upper") return {255, 80, 60, 255};
  if (contour == "lip_lower") return {60, 160, 255, 255};
  if (contour.rfind("lid_upper", 0) == 0) return {255, 220, 40, 255};
  return {80, 230, 120, 255};
}

}  // namespace

render::RgbaImage synth_picture(const SynthScene& scene, const Vertices& vertices, const CaptureFrame& frame,
                                size_t camera_index, render::OffscreenContext& gl, const ImageCrop& crop_in, int scale,
                                const std::string& caption) {
  const Camera& camera = scene.cameras.at(camera_index).camera;
  const render::PinholeCamera full = pinhole_of(camera, vertices);
  const ImageCrop crop = crop_in.width > 0 ? crop_in : ImageCrop{0, 0, camera.width, camera.height};
  const render::PinholeCamera view = render::scaled_camera(crop_camera(full, crop), std::max(1, scale));
  render::ShadedStyle style;
  style.supersample = 2;
  render::RgbaImage image = gl.render_shaded(vertices, scene.labeling.rendered, view, style);
  auto to_view = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() - crop.x0) * scale, (p.y() - crop.y0) * scale);
  };
  for (const CurveTrack& c : frame.curves) {
    if (c.camera != camera.name) continue;
    std::vector<Eigen::Vector2d> points;
    for (const Eigen::Vector2d& p : c.points) points.push_back(to_view(p));
    render::draw_polyline(image, points, 1.5, contour_color(c.contour));
    for (const Eigen::Vector2d& p : points) render::draw_disc(image, p, 2.0, contour_color(c.contour));
  }
  if (auto it = frame.markers.find(camera.name); it != frame.markers.end())
    for (const auto& [name, pixel] : it->second) render::draw_disc(image, to_view(pixel), 3.0, {255, 40, 200, 255});
  if (!caption.empty()) render::draw_text(image, {10, 10}, caption, 2.0, {255, 255, 255, 255});
  return image;
}

}  // namespace oris::synth
