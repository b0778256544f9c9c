// Marker observation on a small mesh made here: depth test, facing, noise, dropout, bundles.
#include <gtest/gtest.h>

#include <cmath>

#include "oris/importer/core/input_error.h"
#include "oris/render/camera.h"
#include "oris/render/offscreen_context.h"
#include "oris/synth/marker_observation.h"

namespace {

using namespace oris;
using namespace oris::importer;
using namespace oris::synth;

// A 10 x 10 square at z = 0 facing +Z (two triangles), a 2 x 2 square at z = 1 in front of its
// centre, and a small triangle at z = 0.5 off to the side wound to face -Z (away from the camera).
struct Scene {
  Vertices V;
  Triangles F;
  Scene() {
    V.resize(11, 3);
    V << -5, -5, 0, 5, -5, 0, 5, 5, 0, -5, 5, 0,  // back square
        -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1,   // occluder
        3, -4, 0.5, 4, -4, 0.5, 3.5, -3, 0.5;     // back-facing triangle
    F.resize(5, 3);
    F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 10, 9;
  }
};

render::PinholeCamera camera_at(const Eigen::Vector3d& eye) {
  const render::Intrinsics k = render::intrinsics_from_fov(640, 480, 60.0);
  return render::make_look_at_camera(k, 640, 480, eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 1.0, 100.0);
}

SkinMarker marker(const char* name, std::array<int, 3> v, std::array<double, 3> w) { return {name, v, w}; }

TEST(SynthMarkers, DepthTestAndFacing) {
  const Scene s;
  const render::PinholeCamera cam = camera_at({0, 0, 20});
  render::OffscreenContext gl(640, 480);
  const render::DepthImage depth = gl.render_depth(s.V, s.F, cam);
  // On the back square, away from the occluder: seen.
  EXPECT_TRUE(marker_visible(s.V, marker("open", {0, 1, 2}, {0.6, 0.3, 0.1}), cam, depth));
  // On the back square behind the occluder (its centre (0, 0, 0)): hidden.
  EXPECT_FALSE(marker_visible(s.V, marker("behind", {0, 1, 2}, {0.5, 0.0, 0.5}), cam, depth));
  // On the occluder: seen.
  EXPECT_TRUE(marker_visible(s.V, marker("front", {4, 5, 6}, {0.2, 0.3, 0.5}), cam, depth));
  // On the triangle wound away from the camera: not seen, though nothing is in front of it.
  EXPECT_FALSE(marker_visible(s.V, marker("away", {8, 10, 9}, {0.3, 0.3, 0.4}), cam, depth));
}

TEST(SynthMarkers, WindingComesFromTheMeshTriangle) {
  const Scene s;
  RigDescription desc;
  desc.markers.push_back({"m", {2, 0, 1}, {0.1, 0.6, 0.3}});  // triangle 0, listed in another order
  const std::vector<SkinMarker> m = skin_markers(desc, s.F, static_cast<int>(s.V.rows()), "test");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].vertices, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m[0].weights, (std::array<double, 3>{0.6, 0.3, 0.1}));
  desc.markers[0].vertices = {0, 1, 11};
  EXPECT_THROW(skin_markers(desc, s.F, static_cast<int>(s.V.rows()), "test"), InputError);
}

TEST(SynthMarkers, NoiseDropoutAndBundles) {
  const Scene s;
  // 200 markers spread over the open part of the back square.
  std::vector<SkinMarker> markers;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.05 + 0.9 * ((i * 37) % 200) / 200.0, b = (1.0 - a) * ((i * 11) % 100) / 100.0;
    const double c = 1.0 - a - b;
    Eigen::Vector3d x = a * s.V.row(0).transpose() + b * s.V.row(1).transpose() + c * s.V.row(2).transpose();
    if (std::abs(x.x()) < 2.6 && std::abs(x.y()) < 2.6) continue;  // leave out those the occluder may hide
    markers.push_back({"m" + std::to_string(i), {0, 1, 2}, {a, b, c}});
  }
  const std::vector<render::PinholeCamera> cams = {camera_at({-4, 0, 20}), camera_at({4, 0, 20})};
  render::OffscreenContext gl(640, 480);
  std::map<std::string, std::map<std::string, Eigen::Vector2d>> clean, noisy;
  std::vector<Camera> cameras;
  double sum = 0.0, sum2 = 0.0;
  size_t n = 0;
  for (size_t ci = 0; ci < cams.size(); ++ci) {
    const render::DepthImage depth = gl.render_depth(s.V, s.F, cams[ci]);
    const std::string name = "cam" + std::to_string(ci);
    cameras.push_back({name, 640, 480, cams[ci].projection, {}, {}, {}});
    SynthRandom r0(1), r1(2), r2(3);
    clean[name] = observe_markers(s.V, markers, cams[ci], depth, {}, r0);
    noisy[name] = observe_markers(s.V, markers, cams[ci], depth, {0.5, 0.0}, r1);
    EXPECT_TRUE(observe_markers(s.V, markers, cams[ci], depth, {0.0, 1.0}, r2).empty());  // all dropped
    EXPECT_GT(clean[name].size(), markers.size() * 9 / 10);  // the plane faces both cameras
    EXPECT_EQ(noisy[name].size(), clean[name].size());     // noise hides nothing
    for (const SkinMarker& m : markers) {
      if (!clean[name].count(m.name)) continue;
      const Eigen::Vector2d exact = render::project(cams[ci].projection, skin_point(s.V, m));
      EXPECT_LT((clean[name].at(m.name) - exact).norm(), 1e-9);
      const Eigen::Vector2d d = noisy[name].at(m.name) - exact;
      sum += d.x() + d.y();
      sum2 += d.squaredNorm();
      n += 2;
    }
  }
  const double mean = sum / n, std_dev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std_dev, 0.5, 0.05);
  // Dropout 0.3: about 30% lost.
  SynthRandom r(9);
  const render::DepthImage depth = gl.render_depth(s.V, s.F, cams[0]);
  const double kept = static_cast<double>(observe_markers(s.V, markers, cams[0], depth, {0.0, 0.3}, r).size()) /
                      static_cast<double>(clean["cam0"].size());
  EXPECT_NEAR(kept, 0.7, 0.1);
  // Noise-free bundles are the skin points.
  const auto bundles = triangulate_bundles(cameras, clean);
  EXPECT_GT(bundles.size(), markers.size() * 8 / 10);
  for (const SkinMarker& m : markers) {
    const bool both = clean["cam0"].count(m.name) && clean["cam1"].count(m.name);
    EXPECT_EQ(bundles.count(m.name), both ? 1u : 0u);
    if (both) {
      EXPECT_LT((bundles.at(m.name) - skin_point(s.V, m)).norm(), 1e-6);
    }
  }
}

TEST(SynthRandom, SameStreamSameNumbersOthersDiffer) {
  SynthRandom a = SynthRandom::for_stream(5, 10, 1, RandomStream::marker_noise);
  SynthRandom b = SynthRandom::for_stream(5, 10, 1, RandomStream::marker_noise);
  SynthRandom c = SynthRandom::for_stream(5, 11, 1, RandomStream::marker_noise);
  for (int i = 0; i < 10; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    EXPECT_NE(x, c.normal());
  }
  // Standard normal moments over many draws.
  SynthRandom r(42);
  double s1 = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s1 += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
  // A fixed seed's first numbers never change (byte-identical captures across platforms and versions).
  SynthRandom fixed(0);
  EXPECT_EQ(fixed.next(), 0xe220a8397b1dcdafULL);  // splitmix64's first output from state 0
}

}  // namespace
