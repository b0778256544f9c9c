// `oris rig preview RIG.rig.json --out IMG.png [--size WxH] [--view ...] [--weights name=v,...]`: a
// headless render (oris_render, OSMesa) of the rig with its annotation drawn over it: markers (dots),
// each contour's candidates (the first, innermost one thicker; lips and lids in their own colours),
// the middle vertices, the cornea outlines and the fixed border. The pictures of docs/.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/render/camera.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/overlay.h"
#include "oris/render/png.h"
#include "oris/render/visibility.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using render::Rgba8;

const char* const kViews[] = {"front", "left", "right", "three-quarter", "mouth", "eye_L", "eye_R"};

// "WxH" with each side in [16, 8192].
std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw UsageError("oris rig preview: --size expects WxH with sides in 16..8192, got '" + text + "'");
  return {w, h};
}

// "name=v,name=v" -> the rig's weight vector (others 0).
Eigen::VectorXd parse_weights(const std::string& text, const BlendshapeRig& rig) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.shape_count());
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("oris rig preview: --weights expects name=value,..., got '" + item + "'");
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    const int shape = rig.find_shape(name);
    if (shape < 0) throw UsageError("oris rig preview: --weights names '" + name + "', which is not a shape of the rig");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
      throw UsageError("oris rig preview: --weights expects a number for '" + name + "', got '" + value + "'");
    w[shape] = v;
  }
  return w;
}

// The head's axes in rig space: left (actor's left), up, forward (out of the face). From the corneas
// and the mouth when the description has them, else rig +x, +y, +z.
struct HeadAxes {
  Vector3d left = Vector3d::UnitX(), up = Vector3d::UnitY(), forward = Vector3d::UnitZ();
};

Vector3d centroid(const Vertices& v, const std::vector<int>& ids) {
  Vector3d c = Vector3d::Zero();
  for (int i : ids) c += v.row(i).transpose();
  return ids.empty() ? c : Vector3d(c / static_cast<double>(ids.size()));
}

std::vector<int> lip_vertices(const RigDescription& d) {
  std::vector<int> ids;
  for (const char* name : {"lip_upper", "lip_lower"}) {
    auto it = d.contours.find(name);
    if (it == d.contours.end()) continue;
    for (const ContourCandidate& c : it->second.candidates) ids.insert(ids.end(), c.vertices.begin(), c.vertices.end());
  }
  return ids;
}

HeadAxes head_axes(const RigDescription& d, const Vertices& v) {
  HeadAxes a;
  const auto l = d.eyes.find("L"), r = d.eyes.find("R");
  if (l != d.eyes.end() && r != d.eyes.end() && (l->second.center - r->second.center).norm() > 0) {
    a.left = (l->second.center - r->second.center).normalized();
    const std::vector<int> lips = lip_vertices(d);
    Vector3d up = Vector3d::UnitY();
    if (!lips.empty()) up = 0.5 * (l->second.center + r->second.center) - centroid(v, lips);
    up -= up.dot(a.left) * a.left;
    if (up.norm() > 1e-9) a.up = up.normalized();
    a.forward = a.left.cross(a.up);
  }
  // The face is on the forward side: the markers (painted on the face) lie ahead of the head's centre.
  if (!d.markers.empty()) {
    Vector3d markers = Vector3d::Zero();
    for (const MarkerPoint& m : d.markers) markers += v.row(m.vertices[0]).transpose();
    markers /= static_cast<double>(d.markers.size());
    const Vector3d centre = 0.5 * (v.colwise().minCoeff() + v.colwise().maxCoeff()).transpose();
    if ((markers - centre).dot(a.forward) < 0) a.forward = -a.forward;
  }
  return a;
}

void add_vertices(std::vector<Vector3d>& points, const Vertices& v, const std::vector<int>& ids) {
  for (int i : ids) points.push_back(v.row(i).transpose());
}

// Points on each cornea's sphere, so a framing includes the whole eye.
void add_sphere(std::vector<Vector3d>& points, const Cornea& c) {
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {-1.0, 1.0}) points.push_back(c.center + s * c.radius * Vector3d::Unit(axis));
}

render::PinholeCamera view_camera(const std::string& view, const RigDescription& d, const Vertices& v, int width,
                                  int height) {
  const HeadAxes a = head_axes(d, v);
  std::vector<Vector3d> points;
  Vector3d toward_camera = a.forward;  // from the face to the camera
  double margin = 0.06;
  if (view == "left") toward_camera = a.left;
  if (view == "right") toward_camera = -a.left;
  if (view == "three-quarter") toward_camera = (a.forward + 0.8 * a.left).normalized();
  if (view == "mouth") {
    add_vertices(points, v, lip_vertices(d));
    if (auto it = d.regions.find("mouth"); points.empty() && it != d.regions.end()) add_vertices(points, v, it->second);
    margin = 0.4;
  } else if (view == "eye_L" || view == "eye_R") {
    const std::string side = view.substr(4);
    for (const auto& [name, contour] : d.contours)
      if (contour.eye == side)
        for (const ContourCandidate& c : contour.candidates) add_vertices(points, v, c.vertices);
    if (auto it = d.eyes.find(side); it != d.eyes.end()) add_sphere(points, it->second);
    margin = 0.35;
  } else {
    auto it = d.regions.find("face");
    if (it != d.regions.end()) add_vertices(points, v, it->second);
  }
  if (points.empty()) {  // no region to frame: the whole mesh
    for (Eigen::Index i = 0; i < v.rows(); ++i) points.push_back(v.row(i).transpose());
  }
  return render::frame_points(points, -toward_camera, a.up, width, height, 25.0, margin);
}

// Draws a polyline of rig-space points, runs through hidden points fainter.
struct Painter {
  render::RgbaImage& image;
  const render::DepthImage& depth;
  const render::PinholeCamera& camera;
  double tolerance;  // rig units, for points on the surface
  double scale;      // pixels per "reference pixel" (720 rows)

  bool visible(const Vector3d& p) const { return render::point_visible(depth, camera, p, tolerance); }
  Vector2d at(const Vector3d& p) const { return render::project(camera.projection, p); }

  void polyline(const std::vector<Vector3d>& points, double width, Rgba8 color, bool closed = false,
                bool fade_hidden = true) const {
    if (points.size() < 2) return;
    Rgba8 faint = color;
    faint.a = static_cast<std::uint8_t>(color.a * 0.3);
    std::vector<Vector2d> run;
    bool run_visible = true;
    const size_t n = points.size() + (closed ? 1 : 0);
    for (size_t i = 0; i < n; ++i) {
      const Vector3d& p = points[i % points.size()];
      const bool vis = !fade_hidden || visible(p);
      if (!run.empty() && vis != run_visible) {  // close the run at this point, start a new one
        run.push_back(at(p));
        render::draw_polyline(image, run, width * scale, run_visible ? color : faint);
        run.assign(1, at(p));
      } else {
        run.push_back(at(p));
      }
      run_visible = vis;
    }
    if (run.size() >= 2) render::draw_polyline(image, run, width * scale, run_visible ? color : faint);
  }

  // A dot with a dark rim; hidden dots are drawn faint.
  void dot(const Vector3d& p, double radius, Rgba8 color) const {
    const bool vis = visible(p);
    Rgba8 rim{0, 0, 0, static_cast<std::uint8_t>(vis ? 200 : 60)};
    if (!vis) color.a = static_cast<std::uint8_t>(color.a * 0.3);
    render::draw_disc(image, at(p), (radius + 1.0) * scale, rim);
    render::draw_disc(image, at(p), radius * scale, color);
  }
};

// The outline a sphere makes in the image: its circle of tangency with the rays from the camera centre.
std::vector<Vector3d> sphere_outline(const Cornea& c, const Vector3d& camera_centre, int segments = 96) {
  const Vector3d to_camera = camera_centre - c.center;
  const double d = to_camera.norm();
  if (!(d > c.radius)) return {};
  const Vector3d axis = to_camera / d;
  const Vector3d centre = c.center + (c.radius * c.radius / d) * axis;
  const double radius = c.radius * std::sqrt(1.0 - (c.radius * c.radius) / (d * d));
  const Vector3d a = axis.unitOrthogonal(), b = axis.cross(a);
  std::vector<Vector3d> points;
  for (int i = 0; i < segments; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / segments;
    points.push_back(centre + radius * (std::cos(t) * a + std::sin(t) * b));
  }
  return points;
}

Rgba8 contour_color(const std::string& name) {
  if (name == "lip_upper") return {255, 150, 30, 255};
  if (name == "lip_lower") return {255, 70, 140, 255};
  if (name.rfind("lid_upper", 0) == 0) return {40, 210, 255, 255};
  return {150, 130, 255, 255};  // lower lids
}

}  // namespace

int run_rig_preview(int argc, char** argv) {
  ArgParser args("oris rig preview",
                 "Renders a rig (headless, OSMesa) with its annotation drawn over it: markers, contour candidates, "
                 "middle vertices, corneas, fixed border.");
  args.positional("RIG.rig.json", "the rig description");
  args.option("out", "IMG.png", "the picture to write", true);
  args.option("size", "WxH", "picture size in pixels", false, "1024x1024");
  args.option("view", "VIEW", "front|left|right|three-quarter|mouth|eye_L|eye_R", false, "front");
  args.option("weights", "NAME=V,...", "blendshape weights to pose the rig with (others 0)");
  args.flag("wireframe", "draw the mesh's edges");
  args.flag("no-legend", "leave out the legend text");
  if (!args.parse(argc, argv)) return 0;

  const std::string view = args.get("view"), out = args.get("out");
  if (std::find(std::begin(kViews), std::end(kViews), view) == std::end(kViews))
    throw UsageError("oris rig preview: --view expects front, left, right, three-quarter, mouth, eye_L or eye_R, got '" +
                     view + "'");
  const auto [width, height] = parse_size(args.get("size"));

  const std::string rig_path = args.get("RIG.rig.json");
  CommandFiles files("oris rig preview");
  files.input("RIG.rig.json", rig_path);
  files.output("--out", out);
  files.check();
  const LoadedRig loaded = load_rig(rig_path);
  files.input("the rig's mesh", loaded.mesh_path);
  files.check();
  const RigDescription& desc = loaded.description;
  const Vertices v = loaded.rig.evaluate(parse_weights(args.get("weights"), loaded.rig));

  const render::PinholeCamera camera = view_camera(view, desc, v, width, height);
  render::OffscreenContext gl(width, height);
  render::ShadedStyle style;
  style.wireframe = args.has("wireframe");
  style.wireframe_width_px = 0.6f;
  style.background = {34, 38, 46, 255};
  render::RgbaImage image = gl.render_shaded(v, loaded.rig.triangles, camera, style);
  const render::DepthImage depth = gl.render_depth(v, loaded.rig.triangles, camera);

  // Points on the surface are "visible" within 0.5% of the camera distance (the surface's slope over
  // a pixel, and lip/lid chains sitting in creases).
  const double distance = (render::camera_centre(camera.projection) - v.colwise().mean().transpose()).norm();
  const Painter paint{image, depth, camera, 0.005 * distance, std::max(1.0, height / 720.0)};

  size_t fixed_visible = 0, markers_visible = 0, candidates = 0;
  for (int id : desc.fixed_vertices) {
    const Vector3d p = v.row(id).transpose();
    if (!paint.visible(p)) continue;  // the border's far side would only clutter the picture
    ++fixed_visible;
    render::draw_disc(image, paint.at(p), 1.6 * paint.scale, {120, 200, 120, 220});
  }
  const Vector3d eye = render::camera_centre(camera.projection);
  for (const auto& [side, cornea] : desc.eyes)
    paint.polyline(sphere_outline(cornea, eye), 1.4, {90, 255, 140, 230}, true, false);
  for (const auto& [name, contour] : desc.contours) {
    const Rgba8 color = contour_color(name);
    // Outer candidates first and thin, the first (innermost) candidate last and thick.
    for (size_t c = contour.candidates.size(); c-- > 0;) {
      const ContourCandidate& cand = contour.candidates[c];
      std::vector<Vector3d> chain;
      for (int id : cand.vertices) chain.push_back(v.row(id).transpose());
      Rgba8 faded = color;
      if (c > 0) faded.a = 150;
      paint.polyline(chain, c == 0 ? 2.6 : 1.0, faded);
      ++candidates;
    }
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      const ContourCandidate& cand = contour.candidates[c];
      if (cand.middle < 0) continue;
      paint.dot(v.row(cand.vertices[static_cast<size_t>(cand.middle)]).transpose(), c == 0 ? 3.0 : 1.8,
                {255, 240, 60, 255});
    }
  }
  for (const MarkerPoint& m : desc.markers) {
    Vector3d p = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) p += m.weights[static_cast<size_t>(k)] * v.row(m.vertices[static_cast<size_t>(k)]).transpose();
    markers_visible += paint.visible(p) ? 1 : 0;
    paint.dot(p, 2.6, {245, 245, 245, 255});
  }

  if (!args.has("no-legend")) {
    const double s = std::max(1.0, std::round(height / 512.0));
    const std::vector<std::pair<std::string, Rgba8>> lines = {
        {rig_path + "  (" + view + ")", {230, 230, 230, 255}},
        {std::to_string(desc.markers.size()) + " markers (white), " + std::to_string(markers_visible) + " visible",
         {245, 245, 245, 255}},
        {"lips: upper / lower candidates, the first thick", {255, 150, 30, 255}},
        {"lids: upper / lower candidates", {40, 210, 255, 255}},
        {"middle vertices (yellow), corneas (green ring)", {255, 240, 60, 255}},
        {std::to_string(desc.fixed_vertices.size()) + " fixed border vertices (green dots)", {120, 200, 120, 255}},
    };
    double widest = 0.0;
    for (const auto& line : lines) widest = std::max(widest, render::text_width(line.first, s));
    const double line_height = 12.0 * s, pad = 6.0 * s;
    render::fill_rect(image, Vector2d(pad, pad),
                      Vector2d(3 * pad + widest, 3 * pad + line_height * static_cast<double>(lines.size())),
                      {0, 0, 0, 150});
    Vector2d at(2 * pad, 2 * pad);
    for (const auto& [text, color] : lines) {
      render::draw_text(image, at, text, s, color);
      at.y() += line_height;
    }
  }
  render::write_png(image, out);
  files.commit();
  std::printf("%s: %dx%d, view %s, %zu of %zu markers visible, %zu contours (%zu candidates), %zu corneas, "
              "%zu of %zu fixed vertices visible\n",
              out.c_str(), width, height, view.c_str(), markers_visible, desc.markers.size(), desc.contours.size(),
              candidates, desc.eyes.size(), fixed_visible, desc.fixed_vertices.size());
  return 0;
}

}  // namespace oris::cli
