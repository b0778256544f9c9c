// Headless rendering (oris_render): one synthetic-capture frame through a 1920x1080 helmet camera.
//   BM_Render_LabelDepth/procedural: label + depth render of an ~8k-vertex mesh, read back and linearized.
//   BM_Render_Shaded/procedural: the same mesh shaded at 2x supersampling, box-filtered, read back.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "oris/render/offscreen_context.h"

using namespace oris::importer;

namespace {

using namespace oris::render;

// A UV sphere of (rings - 1) x segments + 2 vertices (64 x 128: 8,066 vertices, 16,128 triangles).
void make_sphere(double radius, double distance, int rings, int segments, Vertices& v, Triangles& f) {
  const double pi = 3.14159265358979323846;
  v.resize((rings - 1) * segments + 2, 3);
  v.row(0) << 0.0, radius, distance;
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = pi * r / rings, phi = 2 * pi * s / segments;
      v.row(1 + (r - 1) * segments + s) << radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
          distance + radius * std::sin(theta) * std::sin(phi);
    }
  const int south = static_cast<int>(v.rows()) - 1;
  v.row(south) << 0.0, -radius, distance;
  std::vector<int> tris;
  auto add = [&](int a, int b, int c) { tris.insert(tris.end(), {a, b, c}); };
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    add(0, 1 + s1, 1 + s);
    for (int r = 1; r + 1 < rings; ++r) {
      const int a = 1 + (r - 1) * segments + s, b = 1 + (r - 1) * segments + s1;
      add(a, b, b + segments);
      add(a, b + segments, a + segments);
    }
    add(south, 1 + (rings - 2) * segments + s, 1 + (rings - 2) * segments + s1);
  }
  f = Eigen::Map<const Triangles>(tris.data(), static_cast<Eigen::Index>(tris.size() / 3), 3);
}

// A helmet camera 15 units from the mesh centre: the sphere fills most of the 1080 rows.
PinholeCamera helmet_camera() {
  Intrinsics k{1500.0, 1500.0, 960.0, 540.0};
  return make_look_at_camera(k, 1920, 1080, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, -1, 0),
                             1.0, 100.0);
}

void BM_Render_LabelDepth(benchmark::State& state, int rings) {
  Vertices v;
  Triangles f;
  make_sphere(5.0, 15.0, rings, 2 * rings, v, f);
  TriangleLabels labels(f.rows());
  for (Eigen::Index i = 0; i < f.rows(); ++i) labels[i] = static_cast<std::uint8_t>(1 + i % 8);
  const PinholeCamera camera = helmet_camera();
  OffscreenContext gl(camera.width, camera.height);
  LabelRender r;
  gl.render_labels(v, f, labels, camera, 1, r);  // compiles llvmpipe's shaders once
  for (auto _ : state) {
    gl.render_labels(v, f, labels, camera, 1, r);  // a capture's frame loop reuses the images
    benchmark::DoNotOptimize(r.depth.depth.data());
  }
  state.counters["vertices"] = static_cast<double>(v.rows());
  state.counters["triangles"] = static_cast<double>(f.rows());
}
BENCHMARK_CAPTURE(BM_Render_LabelDepth, procedural, 64)->Unit(benchmark::kMillisecond);

void BM_Render_Shaded(benchmark::State& state, int rings) {
  Vertices v;
  Triangles f;
  make_sphere(5.0, 15.0, rings, 2 * rings, v, f);
  const PinholeCamera camera = helmet_camera();
  OffscreenContext gl(camera.width, camera.height);
  ShadedStyle style;
  style.supersample = 2;
  gl.render_shaded(v, f, camera, style);
  for (auto _ : state) {
    RgbaImage image = gl.render_shaded(v, f, camera, style);
    benchmark::DoNotOptimize(image.pixels.data());
  }
}
BENCHMARK_CAPTURE(BM_Render_Shaded, procedural, 64)->Unit(benchmark::kMillisecond);

}  // namespace
