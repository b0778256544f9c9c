#include "oris/synth/footage_surface.h"

#include <cmath>
#include <limits>

#include "oris/importer/core/sphere_fit.h"
#include "oris/render/face_labels.h"
#include "oris/synth/synth_random.h"

using namespace oris::importer;
using oris::render::FaceLabel;
using oris::render::FootageMaterial;
using oris::render::PaintSpot;

namespace oris::synth {

namespace {

constexpr double kExtraDotSpacingMm = 4.0;  // an extra dot's centre from every other dot's
constexpr double kExtraDotReachMm = 15.0;   // extra dots and smudges lie this close to some marker

FootageMaterial material_of(std::uint8_t label) {
  switch (FaceLabel(label)) {
    case FaceLabel::upper_lip:
    case FaceLabel::lower_lip: return FootageMaterial::lip;
    case FaceLabel::eyeball: return FootageMaterial::eyeball;
    case FaceLabel::mouth_interior: return FootageMaterial::mouth_interior;
    case FaceLabel::teeth: return FootageMaterial::teeth;
    default: return FootageMaterial::skin;
  }
}

Eigen::Vector3d triangle_point(const Vertices& v, const Triangles& t, Eigen::Index f, double a, double b) {
  if (a + b > 1.0) {
    a = 1.0 - a;
    b = 1.0 - b;
  }
  return (1.0 - a - b) * v.row(t(f, 0)).transpose() + a * v.row(t(f, 1)).transpose() + b * v.row(t(f, 2)).transpose();
}

}  // namespace

Stipple paint_stipple(const SynthScene& scene, std::uint64_t seed) {
  const Vertices& neutral = scene.rig->neutral;
  const double mm = 0.1 * scene.cm;
  Stipple out;
  std::vector<Eigen::Vector3d> dots;
  for (const SkinMarker& m : scene.markers) {
    dots.push_back(skin_point(neutral, m));
    out.spots.push_back(PaintSpot{dots.back(), 0.5 * kDotDiameterMm * mm, 0.92, 0.0});
  }
  out.marker_dots = int(out.spots.size());
  // Skin triangles among the markers: where extra dots and smudges go.
  const FaceLabeling& L = scene.labeling;
  std::vector<Eigen::Index> candidates;
  for (Eigen::Index f = 0; f < L.rendered.rows(); ++f) {
    if (FaceLabel(L.rendered_labels[f]) != FaceLabel::skin) continue;
    const Eigen::Vector3d c = triangle_point(neutral, L.rendered, f, 1.0 / 3.0, 1.0 / 3.0);
    for (const Eigen::Vector3d& d : dots)
      if ((c - d).norm() < kExtraDotReachMm * mm) {
        candidates.push_back(f);
        break;
      }
  }
  if (candidates.empty()) return out;
  SynthRandom random = SynthRandom::for_stream(seed, 0, 0, RandomStream::footage_paint);
  auto random_point = [&] {
    const Eigen::Index f = candidates[std::min(candidates.size() - 1, size_t(random.uniform() * double(candidates.size())))];
    const double a = random.uniform(), b = random.uniform();
    return triangle_point(neutral, L.rendered, f, a, b);
  };
  const int extra = int(std::lround(kExtraDotFraction * out.marker_dots));
  for (int k = 0; k < extra; ++k)
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Eigen::Vector3d p = random_point();
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& d : dots) nearest = std::min(nearest, (p - d).norm());
      if (nearest < kExtraDotSpacingMm * mm) continue;
      dots.push_back(p);
      out.spots.push_back(PaintSpot{p, 0.5 * kDotDiameterMm * mm * (0.85 + 0.3 * random.uniform()), 0.92, 0.0});
      ++out.extra_dots;
      break;
    }
  for (int k = 0; k < kSmudgeCount; ++k) {
    const Eigen::Vector3d p = random_point();
    out.spots.push_back(PaintSpot{p, (2.5 + 2.5 * random.uniform()) * mm, 0.15 + 0.2 * random.uniform(), 0.7});
    ++out.smudges;
  }
  return out;
}

render::FootageSurface footage_surface(const SynthScene& scene, const Stipple& stipple, std::uint64_t seed) {
  const FaceLabeling& L = scene.labeling;
  render::FootageSurface s;
  s.neutral = scene.rig->neutral;
  s.triangles = L.rendered;
  s.materials.reserve(size_t(L.rendered.rows()));
  for (Eigen::Index f = 0; f < L.rendered.rows(); ++f) s.materials.push_back(material_of(L.rendered_labels[f]));
  s.spots = stipple.spots;
  s.unit_per_mm = 0.1 * scene.cm;
  s.seed = std::uint32_t(seed);
  // The eyes: a sphere fitted to each side's eyeball vertices, looking down +Z (the rigs' forward).
  for (int side : {+1, -1}) {
    std::vector<int> vertices;
    std::vector<bool> seen(size_t(s.neutral.rows()), false);
    for (Eigen::Index f = 0; f < L.rendered.rows(); ++f) {
      if (s.materials[size_t(f)] != FootageMaterial::eyeball) continue;
      for (int c = 0; c < 3; ++c) {
        const int v = L.rendered(f, c);
        if (!seen[size_t(v)] && s.neutral(v, 0) * side > 0) {
          seen[size_t(v)] = true;
          vertices.push_back(v);
        }
      }
    }
    if (vertices.size() < 8) continue;
    try {
      const SphereFit fit = fit_sphere(s.neutral, vertices);
      s.eyes.push_back(render::FootageEye{fit.center, fit.radius, Eigen::Vector3d::UnitZ()});
    } catch (const std::invalid_argument&) {
      // An eyeball too flat to fit: it keeps the sclera everywhere.
    }
  }
  return s;
}

}  // namespace oris::synth
