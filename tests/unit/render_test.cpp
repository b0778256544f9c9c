// Headless OSMesa rendering (oris_render): the camera model matches what GL rasterizes, labels cover
// exactly the pixel centres inside the projected triangles, depth is the camera depth of the surface,
// read-back is top-row-first, shading follows the lights, PNGs round-trip, contexts are reusable.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

#include "oris/render/camera.h"
#include "oris/render/image.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/overlay.h"
#include "oris/render/png.h"
#include "oris/render/render_error.h"
#include "oris/render/visibility.h"

using namespace oris::importer;

namespace {

using namespace oris::render;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr int kWidth = 320, kHeight = 240;
constexpr double kFx = 300.0, kFy = 310.0, kCx = 160.0, kCy = 120.0;

// Camera at the origin looking down +z with image-down = +y: u = fx x / z + cx, v = fy y / z + cy.
PinholeCamera test_camera(int width = kWidth, int height = kHeight) {
  Intrinsics k;
  k.fx = kFx * width / kWidth;
  k.fy = kFy * height / kHeight;
  k.cx = kCx * width / kWidth;
  k.cy = kCy * height / kHeight;
  return make_look_at_camera(k, width, height, Vector3d::Zero(), Vector3d(0, 0, 1), Vector3d(0, -1, 0), 0.5, 100.0);
}

// The tilted plane z = 5 + 0.3 x + 0.2 y: along the ray through pixel (u, v) its depth (z) is
// 5 / (1 - 0.3 a - 0.2 b) with a = (u - cx) / fx, b = (v - cy) / fy.
double plane_depth_at_pixel(const Vector2d& uv, const Intrinsics& k) {
  const double a = (uv.x() - k.cx) / k.fx, b = (uv.y() - k.cy) / k.fy;
  return 5.0 / (1.0 - 0.3 * a - 0.2 * b);
}
Vector3d plane_point_at_pixel(const Vector2d& uv, const Intrinsics& k) {
  const double t = plane_depth_at_pixel(uv, k);
  return t * Vector3d((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy, 1.0);
}
Intrinsics test_intrinsics() { return {kFx, kFy, kCx, kCy}; }

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double distance_to_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Independent point-in-triangle test in pixel space; `edge_distance` gets the distance to the nearest edge.
bool inside_triangle(const Vector2d& p, const std::array<Vector2d, 3>& t, double* edge_distance) {
  const double e0 = cross2(t[1] - t[0], p - t[0]), e1 = cross2(t[2] - t[1], p - t[1]), e2 = cross2(t[0] - t[2], p - t[2]);
  *edge_distance = std::min({distance_to_segment(p, t[0], t[1]), distance_to_segment(p, t[1], t[2]),
                             distance_to_segment(p, t[2], t[0])});
  return (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
}

// A mesh of triangles whose corners project to the given pixel positions and lie on the tilted plane.
struct PixelMesh {
  Vertices vertices;
  Triangles triangles;
  TriangleLabels labels;
  std::vector<std::array<Vector2d, 3>> pixel_triangles;
};
PixelMesh mesh_from_pixels(const std::vector<std::array<Vector2d, 3>>& tris, const std::vector<std::uint8_t>& labels) {
  PixelMesh m;
  m.pixel_triangles = tris;
  m.vertices.resize(static_cast<Eigen::Index>(tris.size()) * 3, 3);
  m.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  m.labels.resize(static_cast<Eigen::Index>(tris.size()));
  for (size_t f = 0; f < tris.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index v = static_cast<Eigen::Index>(f) * 3 + c;
      m.vertices.row(v) = plane_point_at_pixel(tris[f][static_cast<size_t>(c)], test_intrinsics()).transpose();
      m.triangles(static_cast<Eigen::Index>(f), c) = static_cast<int>(v);
    }
    m.labels[static_cast<Eigen::Index>(f)] = labels[f];
  }
  return m;
}

struct CoverageCheck {
  int tested = 0, skipped = 0, mismatched = 0;
};

// Compares every pixel's label with the independent coverage test at `scale` x resolution; pixels
// whose centre lies within `tolerance_px` (of the rendered image) of an edge are not compared.
CoverageCheck check_coverage(const LabelImage& labels, const PixelMesh& mesh, double scale, double tolerance_px) {
  CoverageCheck out;
  for (int y = 0; y < labels.height; ++y)
    for (int x = 0; x < labels.width; ++x) {
      const Vector2d centre((x + 0.5) / scale, (y + 0.5) / scale);
      std::uint8_t expected = 0;
      bool near_edge = false;
      for (size_t f = 0; f < mesh.pixel_triangles.size(); ++f) {
        double distance = 0;
        if (inside_triangle(centre, mesh.pixel_triangles[f], &distance)) expected = mesh.labels[static_cast<Eigen::Index>(f)];
        if (distance * scale < tolerance_px) near_edge = true;
      }
      if (near_edge) {
        ++out.skipped;
        continue;
      }
      ++out.tested;
      if (labels.at(x, y) != expected) ++out.mismatched;
    }
  return out;
}

// A quad (two triangles, labels 3 and 5) whose corners sit on the rasterizer's 1/256 px grid (here
// 1/8 px), so GL's sub-pixel snapping moves nothing.
PixelMesh grid_quad() {
  const Vector2d a(37.125, 21.5), b(291.75, 48.375), c(270.625, 219.875), d(12.5, 190.25);
  return mesh_from_pixels({{a, b, c}, {a, c, d}}, {3, 5});
}

TEST(Render, ReportsItsOpenGL) {
  OffscreenContext gl(64, 48);
  const std::string version = gl.gl_version(), renderer = gl.gl_renderer();
  std::printf("GL_VERSION: %s\nGL_RENDERER: %s\n", version.c_str(), renderer.c_str());
  EXPECT_FALSE(version.empty());
  EXPECT_FALSE(renderer.empty());
}

// No usable software driver: a RenderError that says what to install or set, not a crash.
TEST(Render, ContextCreationFailureSaysWhy) {
  const char* old = std::getenv("GALLIUM_DRIVER");
  const std::string saved = old ? old : "";
  ::setenv("GALLIUM_DRIVER", "no_such_driver", 1);
  try {
    OffscreenContext gl(16, 16);
    ADD_FAILURE() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("llvmpipe"), std::string::npos) << message;
    EXPECT_NE(message.find("GALLIUM_DRIVER"), std::string::npos) << message;
  }
  if (old)
    ::setenv("GALLIUM_DRIVER", saved.c_str(), 1);
  else
    ::unsetenv("GALLIUM_DRIVER");
}

TEST(RenderCamera, GlProjectionMapsToThePixelsOfP) {
  const PinholeCamera cam = make_look_at_camera(intrinsics_from_fov(640, 360, 40.0), 640, 360, Vector3d(3, 1, -20),
                                                Vector3d(0.5, -0.2, 0.3), Vector3d(0.1, 1, 0), 1.0, 60.0);
  const Eigen::Matrix4d gl = gl_projection(cam), gl_upright = gl_projection(cam, GlRows::window_order);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    const Vector3d x(coord(rng), coord(rng), coord(rng));
    const Eigen::Vector4d clip = gl * x.homogeneous(), clip_upright = gl_upright * x.homogeneous();
    const Vector3d ndc = clip.head<3>() / clip.w();
    // GL's viewport transform: window = (ndc + 1) / 2 * size.
    const Vector2d window((ndc.x() + 1) * 0.5 * cam.width, (ndc.y() + 1) * 0.5 * cam.height);
    const double window_y_upright = (clip_upright.y() / clip_upright.w() + 1) * 0.5 * cam.height;
    const Vector2d uv = project(cam.projection, x);
    EXPECT_NEAR(window.x(), uv.x(), 1e-9);
    EXPECT_NEAR(window.y(), uv.y(), 1e-9);  // image row order: GL row r is image row r
    EXPECT_NEAR(window_y_upright, cam.height - uv.y(), 1e-9);
    // The clip w is the distance along the optical axis from the camera centre.
    const Vector3d centre = camera_centre(cam.projection);
    EXPECT_NEAR(clip.w(), (x - centre).dot(optical_axis(cam.projection)), 1e-9);
    EXPECT_NEAR(camera_depth(cam.projection, x), clip.w(), 1e-9);
    EXPECT_NEAR(linearize_window_depth(0.5 * (ndc.z() + 1), cam.near_depth, cam.far_depth), clip.w(), 1e-9 * clip.w());
  }
  EXPECT_NEAR((camera_centre(cam.projection) - Vector3d(3, 1, -20)).norm(), 0.0, 1e-9);
  // Scaling P does not change the depth; the target projects to the principal point.
  EXPECT_NEAR(camera_depth(-3.0 * cam.projection, Vector3d(0.5, -0.2, 0.3)), (Vector3d(0.5, -0.2, 0.3) - Vector3d(3, 1, -20)).norm(), 1e-9);
  EXPECT_NEAR((project(cam.projection, Vector3d(0.5, -0.2, 0.3)) - Vector2d(320, 180)).norm(), 0.0, 1e-9);
  // Image up is roughly `up`: a point above the target is higher (smaller v).
  EXPECT_LT(project(cam.projection, Vector3d(0.5, 0.8, 0.3)).y(), 180.0);
}

// (a) label coverage is exactly the pixel centres inside the projected triangles.
TEST(Render, LabelsCoverExactlyThePixelCentresInsideTheTriangles) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(kWidth, kHeight);
  const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera());
  ASSERT_EQ(r.labels.width, kWidth);
  ASSERT_EQ(r.labels.height, kHeight);
  const CoverageCheck c = check_coverage(r.labels, quad, 1.0, 1e-3);
  std::printf("grid quad: %d pixels compared, %d within 1e-3 px of an edge, %d differ\n", c.tested, c.skipped, c.mismatched);
  EXPECT_EQ(c.mismatched, 0);
  EXPECT_GT(c.tested, kWidth * kHeight * 9 / 10);
}

// (a) generic vertices: GL snaps them to its 1/2^GL_SUBPIXEL_BITS (llvmpipe: 1/256) px grid, which
// moves an edge by at most 1/256 px (both ends by at most 1/512 px in x and y).
TEST(Render, LabelsOfGenericTrianglesDifferOnlyWithinTheSnapOfAnEdge) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40.0, kWidth + 40.0), v(-40.0, kHeight + 40.0);
  std::vector<std::array<Vector2d, 3>> tris;
  std::vector<std::uint8_t> labels;
  for (int i = 0; i < 6; ++i) {
    tris.push_back({Vector2d(u(rng), v(rng)), Vector2d(u(rng), v(rng)), Vector2d(u(rng), v(rng))});
    labels.push_back(static_cast<std::uint8_t>(10 + i));
  }
  // Overlapping triangles on one plane would fight in depth: render each one on its own.
  OffscreenContext gl(kWidth, kHeight);
  int tested = 0, mismatched = 0, strict_mismatched = 0;
  for (size_t i = 0; i < tris.size(); ++i) {
    const PixelMesh one = mesh_from_pixels({tris[i]}, {labels[i]});
    const LabelRender r = gl.render_labels(one.vertices, one.triangles, one.labels, test_camera());
    const CoverageCheck c = check_coverage(r.labels, one, 1.0, 1.0 / 256.0);
    const CoverageCheck strict = check_coverage(r.labels, one, 1.0, 1e-3);
    tested += c.tested;
    mismatched += c.mismatched;
    strict_mismatched += strict.mismatched;
  }
  std::printf("generic triangles: %d pixels compared, %d differ beyond 1/256 px of an edge, %d beyond 1e-3 px\n", tested,
              mismatched, strict_mismatched);
  EXPECT_EQ(mismatched, 0);
}

// (a) with supersampling the label image is the full-resolution coverage of the scaled camera.
TEST(Render, SupersampledLabelsKeepTheFullResolution) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(kWidth, kHeight);
  const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera(), 3);
  ASSERT_EQ(r.labels.width, 3 * kWidth);
  ASSERT_EQ(r.labels.height, 3 * kHeight);
  EXPECT_EQ(r.supersample, 3);
  EXPECT_EQ(r.camera.width, 3 * kWidth);
  const CoverageCheck c = check_coverage(r.labels, quad, 3.0, 1e-3);
  EXPECT_EQ(c.mismatched, 0);
  EXPECT_GT(c.tested, 9 * kWidth * kHeight * 9 / 10);
}

// (b) depth is the plane's analytic camera depth where covered, +inf elsewhere.
TEST(Render, DepthIsTheAnalyticDepthOfThePlane) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(kWidth, kHeight);
  const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera());
  const DepthImage only_depth = gl.render_depth(quad.vertices, quad.triangles, test_camera());
  double worst = 0.0;
  int covered = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const float d = r.depth.at(x, y);
      EXPECT_EQ(only_depth.at(x, y), d);
      if (r.labels.at(x, y) == 0) {
        EXPECT_TRUE(std::isinf(d) && d > 0) << x << "," << y;
        continue;
      }
      ++covered;
      const double expected = plane_depth_at_pixel(Vector2d(x + 0.5, y + 0.5), test_intrinsics());
      worst = std::max(worst, std::abs(d - expected) / expected);
    }
  std::printf("depth: %d covered pixels, worst relative error %.3g\n", covered, worst);
  EXPECT_GT(covered, kWidth * kHeight / 2);
  EXPECT_LT(worst, 1e-3);
}

// (c) a point behind the quad is hidden, one in front of it visible.
TEST(Render, PointsBehindTheSurfaceAreHidden) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(kWidth, kHeight);
  for (int k : {1, 2}) {
    const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera(), k);
    for (const Vector2d& uv : {Vector2d(150.3, 120.7), Vector2d(60.2, 170.1), Vector2d(250.6, 70.4)}) {
      const Vector3d on_surface = plane_point_at_pixel(uv, test_intrinsics());
      const Vector3d ray = on_surface.normalized();
      EXPECT_FALSE(point_visible(r.depth, r.camera, on_surface + 0.2 * ray, 0.01));
      EXPECT_TRUE(point_visible(r.depth, r.camera, on_surface - 0.2 * ray, 0.01));
      EXPECT_TRUE(point_visible(r.depth, r.camera, on_surface - 0.002 * ray, 0.01));
    }
    // Outside the quad nothing hides a point; outside the image nothing is visible.
    EXPECT_TRUE(point_visible(r.depth, r.camera, 20.0 * Vector3d((2.0 - kCx) / kFx, (2.0 - kCy) / kFy, 1.0), 0.01));
    EXPECT_FALSE(point_visible(r.depth, r.camera, Vector3d(100.0, 0.0, 5.0), 0.01));
    EXPECT_FALSE(point_visible(r.depth, r.camera, Vector3d(0.0, 0.0, -5.0), 0.01));
  }
}

// (d) row 0 is the top of the picture: a triangle in the top-left corner shows there.
TEST(Render, RowZeroIsTheTop) {
  const PixelMesh corner = mesh_from_pixels({{Vector2d(4, 4), Vector2d(80, 4), Vector2d(4, 60)}}, {9});
  OffscreenContext gl(kWidth, kHeight);
  const LabelRender r = gl.render_labels(corner.vertices, corner.triangles, corner.labels, test_camera());
  EXPECT_EQ(r.labels.at(10, 10), 9);
  EXPECT_EQ(r.labels.at(10, kHeight - 11), 0);
  EXPECT_EQ(r.labels.at(kWidth - 11, 10), 0);
  EXPECT_EQ(r.labels.at(0, 0), 0);
  ShadedStyle style;
  style.background = {0, 0, 0, 255};
  style.supersample = 1;
  const RgbaImage shaded = gl.render_shaded(corner.vertices, corner.triangles, test_camera(), style);
  EXPECT_GT(shaded.pixel(10, 10).r, 40);
  EXPECT_EQ(shaded.pixel(10, kHeight - 11).r, 0);
}

// A UV sphere: (rings - 1) x segments + 2 vertices.
void make_sphere(const Vector3d& centre, double radius, int rings, int segments, Vertices& v, Triangles& f) {
  const double pi = 3.14159265358979323846;
  v.resize((rings - 1) * segments + 2, 3);
  v.row(0) = (centre + Vector3d(0, radius, 0)).transpose();
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = pi * r / rings, phi = 2 * pi * s / segments;
      v.row(1 + (r - 1) * segments + s) =
          (centre + radius * Vector3d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi))).transpose();
    }
  const int south = static_cast<int>(v.rows()) - 1;
  v.row(south) = (centre - Vector3d(0, radius, 0)).transpose();
  std::vector<Eigen::Vector3i> tris;
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    tris.emplace_back(0, 1 + s1, 1 + s);
    for (int r = 1; r + 1 < rings; ++r) {
      const int a = 1 + (r - 1) * segments + s, b = 1 + (r - 1) * segments + s1, c = a + segments, d = b + segments;
      tris.emplace_back(a, b, d);
      tris.emplace_back(a, d, c);
    }
    tris.emplace_back(south, 1 + (rings - 2) * segments + s, 1 + (rings - 2) * segments + s1);
  }
  f.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) f.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
}

int luminance(const RgbaImage& im, const Vector2d& uv) {
  const Rgba8 p = im.pixel(static_cast<int>(uv.x()), static_cast<int>(uv.y()));
  return p.r + p.g + p.b;
}

// (e) a lit sphere is brighter where it faces the light.
TEST(Render, ShadedSphereIsBrighterFacingTheLight) {
  Vertices v;
  Triangles f;
  const Vector3d centre(0, 0, 10);
  make_sphere(centre, 2.0, 48, 96, v, f);
  const PinholeCamera cam = test_camera();
  OffscreenContext gl(kWidth, kHeight);
  const Vector2d middle = project(cam.projection, centre);
  const double radius_px = kFx * 2.0 / 10.0;  // about 60 px

  ShadedStyle headlight_only;
  headlight_only.key_light = 0.0f;
  const RgbaImage a = gl.render_shaded(v, f, cam, headlight_only);
  ASSERT_EQ(a.width, kWidth);
  ASSERT_EQ(a.height, kHeight);
  EXPECT_GT(luminance(a, middle), luminance(a, middle + Vector2d(0.85 * radius_px, 0)) + 30);
  EXPECT_GT(luminance(a, middle), luminance(a, middle + Vector2d(0, -0.85 * radius_px)) + 30);

  // The key light comes from above-left of the camera: the upper-left of the sphere is brighter
  // than the lower-right.
  ShadedStyle key_only;
  key_only.headlight = 0.0f;
  const RgbaImage b = gl.render_shaded(v, f, cam, key_only);
  const Vector2d offset = 0.6 * radius_px * Vector2d(1, 1).normalized();
  EXPECT_GT(luminance(b, middle - offset), luminance(b, middle + offset) + 30);

  // The wireframe darkens some pixels and leaves the background alone.
  ShadedStyle wire = headlight_only;
  wire.wireframe = true;
  const RgbaImage c = gl.render_shaded(v, f, cam, wire);
  long sum_a = 0, sum_c = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    sum_a += a.pixels[i];
    sum_c += c.pixels[i];
  }
  EXPECT_LT(sum_c, sum_a);
  EXPECT_EQ(c.pixel(2, 2).r, headlight_only.background.r);
}

// (f) PNG write then read back gives the same pixels.
TEST(Render, PngRoundTrips) {
  RgbaImage image(37, 23);
  std::mt19937 rng(3);
  for (std::uint8_t& p : image.pixels) p = static_cast<std::uint8_t>(rng() & 0xff);
  draw_disc(image, Vector2d(10, 10), 4, {255, 0, 0, 255});
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "oris_render_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "roundtrip.png").string();
  write_png(image, path);
  const RgbaImage back = read_png(path);
  EXPECT_EQ(back.width, image.width);
  EXPECT_EQ(back.height, image.height);
  EXPECT_EQ(back.pixels, image.pixels);
  std::filesystem::remove_all(dir);
  EXPECT_ANY_THROW(read_png((dir / "missing.png").string()));
}

long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;
}

// (g) one context renders many frames, at two sizes, without growing.
TEST(Render, ContextRendersManyFramesAtTwoSizesWithoutLeaking) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(kWidth, kHeight);
  ShadedStyle style;
  style.supersample = 1;
  const PinholeCamera big_camera = test_camera(640, 480), small_camera = test_camera(400, 300);
  const LabelRender first = gl.render_labels(quad.vertices, quad.triangles, quad.labels, big_camera);
  for (int warm_up = 0; warm_up < 4; ++warm_up) {  // let the allocator and llvmpipe's caches settle
    gl.render_labels(quad.vertices, quad.triangles, quad.labels, warm_up % 2 ? big_camera : small_camera);
    gl.render_shaded(quad.vertices, quad.triangles, warm_up % 2 ? small_camera : big_camera, style);
  }
  const long before = resident_kib();
  for (int frame = 0; frame < 50; ++frame) {
    const bool big = frame % 2 == 0;
    const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, big ? big_camera : small_camera);
    ASSERT_EQ(r.labels.width, big ? 640 : 400);
    if (big) {
      EXPECT_EQ(r.labels.labels, first.labels.labels);
    }
    const RgbaImage s = gl.render_shaded(quad.vertices, quad.triangles, big ? small_camera : big_camera, style);
    ASSERT_EQ(s.width, big ? 400 : 640);
  }
  const long growth_kib = resident_kib() - before;
  std::printf("resident memory growth over 50 frames (100 renders, 100 resizes): %ld KiB\n", growth_kib);
  // Resizing OSMesa's own framebuffer leaks its buffers (docs/benchmarks.md, "Rendering"); the FBO path
  // must not.
  // (AddressSanitizer keeps freed memory in quarantine, so resident memory says nothing there.)
#if defined(__SANITIZE_ADDRESS__)
  std::printf("AddressSanitizer build: resident memory not compared\n");
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  std::printf("AddressSanitizer build: resident memory not compared\n");
#else
  EXPECT_LT(growth_kib, 16 * 1024);
#endif
#else
  EXPECT_LT(growth_kib, 16 * 1024);
#endif
}

// One context per thread: contexts on different threads render at the same time, each correctly.
TEST(Render, ContextsOnSeveralThreadsRenderTheSame) {
  const PixelMesh quad = grid_quad();
  const LabelRender reference = OffscreenContext(kWidth, kHeight).render_labels(quad.vertices, quad.triangles, quad.labels, test_camera());
  std::vector<int> mismatches(3, 0);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < mismatches.size(); ++t)
    threads.emplace_back([&, t] {
      OffscreenContext gl(kWidth, kHeight);
      for (int frame = 0; frame < 10; ++frame) {
        const LabelRender r = gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera());
        mismatches[t] += r.labels.labels != reference.labels.labels || r.depth.depth != reference.depth.depth;
      }
    });
  for (std::thread& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(Render, RejectsBadArguments) {
  const PixelMesh quad = grid_quad();
  OffscreenContext gl(32, 32);
  EXPECT_THROW(gl.render_labels(quad.vertices, quad.triangles, quad.labels, test_camera(), 5), std::invalid_argument);
  TriangleLabels too_few(1);
  too_few << 1;
  EXPECT_THROW(gl.render_labels(quad.vertices, quad.triangles, too_few, test_camera()), std::invalid_argument);
  Triangles bad = quad.triangles;
  bad(0, 1) = 99;
  EXPECT_THROW(gl.render_depth(quad.vertices, bad, test_camera()), std::invalid_argument);
  EXPECT_ANY_THROW(gl.render_depth(quad.vertices, quad.triangles, test_camera(20000, 10)));
}

TEST(RenderOverlay, DiscsAndLinesCoverTheirPixels) {
  RgbaImage image(60, 40, {0, 0, 0, 255});
  draw_disc(image, Vector2d(20.0, 20.0), 5.0, {255, 255, 255, 255});
  EXPECT_EQ(image.pixel(20, 20).r, 255);            // centre
  EXPECT_EQ(image.pixel(23, 20).r, 255);            // 3.5 px from the centre
  EXPECT_EQ(image.pixel(27, 20).r, 0);              // 7.5 px away
  draw_polyline(image, {Vector2d(40, 5), Vector2d(40, 35), Vector2d(55, 35)}, 2.0, {0, 255, 0, 255});
  EXPECT_EQ(image.pixel(39, 20).g, 255);  // centre 39.5: 0.5 px from the line, inside the 1 px half-width
  EXPECT_EQ(image.pixel(40, 20).g, 255);
  EXPECT_EQ(image.pixel(43, 20).g, 0);
  EXPECT_EQ(image.pixel(50, 34).g, 255);
  const double w = draw_text(image, Vector2d(2, 2), "oris", 1.0, {255, 0, 0, 255});
  EXPECT_GT(w, 10.0);
  int red = 0;
  for (int y = 0; y < 14; ++y)
    for (int x = 0; x < 30; ++x) red += image.pixel(x, y).r > 100 ? 1 : 0;
  EXPECT_GT(red, 10);
}

}  // namespace
