// The contour constraints (paper 4.2): silhouette edges on a sphere with a known rim, the occluding
// contour chosen on the procedural face's rolled lips checked against the synth's traced curves,
// end-point + arc-length correspondence, and the lid rays cast onto the cornea sphere.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/solve/eyelid_cornea.h"
#include "oris/importer/solve/silhouette.h"
#include "oris/importer/core/triangulate.h"
#include "oris/render/camera.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/synthesize.h"

namespace {

using namespace oris;
using namespace oris::importer;

// A UV sphere of radius 1 about the origin, axis +Z: `rings` latitude loops (rings odd, so the middle
// one, index rings / 2, is the equator z = 0) of `segments` vertices, plus the two poles (last two
// vertices). Triangles counter-clockwise seen from outside.
struct UvSphere {
  Vertices V;
  Triangles F;
  int rings = 0, segments = 0;
  int vertex(int ring, int segment) const { return ring * segments + (segment % segments); }
  std::vector<int> loop(int ring) const {  // the latitude loop, closed (first vertex repeated)
    std::vector<int> l;
    for (int s = 0; s <= segments; ++s) l.push_back(vertex(ring, s));
    return l;
  }
};

UvSphere uv_sphere(int rings, int segments) {
  UvSphere s;
  s.rings = rings;
  s.segments = segments;
  s.V.resize(rings * segments + 2, 3);
  for (int r = 0; r < rings; ++r) {
    const double lat = std::numbers::pi * (0.5 - (r + 1.0) / (rings + 1.0));  // ring 0 near the north pole
    for (int k = 0; k < segments; ++k) {
      const double lon = 2.0 * std::numbers::pi * k / segments;
      s.V.row(s.vertex(r, k)) << std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat);
    }
  }
  const int north = rings * segments, south = north + 1;
  s.V.row(north) << 0, 0, 1;
  s.V.row(south) << 0, 0, -1;
  std::vector<Eigen::Vector3i> tris;
  for (int k = 0; k < segments; ++k) {
    tris.emplace_back(north, s.vertex(0, k), s.vertex(0, k + 1));
    tris.emplace_back(south, s.vertex(rings - 1, k + 1), s.vertex(rings - 1, k));
    for (int r = 0; r + 1 < rings; ++r) {
      tris.emplace_back(s.vertex(r, k), s.vertex(r + 1, k), s.vertex(r + 1, k + 1));
      tris.emplace_back(s.vertex(r, k), s.vertex(r + 1, k + 1), s.vertex(r, k + 1));
    }
  }
  s.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) s.F.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
  return s;
}

// A camera at `centre` looking at the origin: P = K [R | -R C], focal 1000 px, principal point (960, 540).
Projection look_at_origin(const Eigen::Vector3d& centre, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (-centre).normalized();
  const Eigen::Vector3d x = z.cross(-up).normalized();  // image right
  const Eigen::Vector3d y = z.cross(x);                  // image down
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix3d K;
  K << 1000, 0, 960, 0, 1000, 540, 0, 0, 1;
  Projection P;
  P.leftCols<3>() = K * R;
  P.col(3) = -K * R * centre;
  return P;
}

TEST(SolveSilhouette, SphereTrianglesAreOutwardAndTheEquatorIsTheRimSeenFromThePole) {
  const UvSphere s = uv_sphere(15, 32);
  // Outward winding, checked independently: the signed volume is that of a positive (inscribed) solid.
  double volume = 0.0;
  for (int t = 0; t < s.F.rows(); ++t)
    volume += s.V.row(s.F(t, 0)).dot(s.V.row(s.F(t, 1)).cross(s.V.row(s.F(t, 2)))) / 6.0;
  ASSERT_GT(volume, 3.5);  // 4/3 pi = 4.19 for the sphere itself

  const SilhouetteTopology topo = silhouette_topology(s.F);
  const Eigen::Vector3d C(0, 0, 1000);  // far above the north pole: the rim is 0.06 degrees from the equator
  const std::vector<int> equator = s.loop(7);
  EXPECT_EQ(count_silhouette_edges(topo, s.V, C, equator), s.segments);
  for (int ring : {2, 5, 6, 8, 9, 12}) EXPECT_EQ(count_silhouette_edges(topo, s.V, C, s.loop(ring)), 0) << ring;
  // Front-facing: exactly the northern hemisphere's triangles (their centroid has z > 0).
  const std::vector<char> front = front_facing_triangles(s.V, s.F, C);
  for (int t = 0; t < s.F.rows(); ++t) {
    const double zc = (s.V(s.F(t, 0), 2) + s.V(s.F(t, 1), 2) + s.V(s.F(t, 2), 2)) / 3.0;
    EXPECT_EQ(front[static_cast<size_t>(t)] != 0, zc > 0.0) << t;
  }
  // Not a mesh edge (two vertices across the sphere): never a silhouette edge.
  EXPECT_FALSE(is_silhouette_edge(topo, s.V, C, s.vertex(7, 0), s.vertex(7, 16)));

  // Seen from the side (+X, 1000 away) the rim is the meridian at longitude 90 degrees (segment 8),
  // made of meridian edges: the equator, which crosses it, has none.
  const Eigen::Vector3d side(1000, 0, 0);
  EXPECT_EQ(count_silhouette_edges(topo, s.V, side, equator), 0);
  std::vector<int> meridian;  // longitude 90 degrees from ring 1 to ring 13
  for (int r = 1; r <= 13; ++r) meridian.push_back(s.vertex(r, 8));
  EXPECT_EQ(count_silhouette_edges(topo, s.V, side, meridian), 12);
}

TEST(SolveSilhouette, ProjectionCentreIsTheCameraCentre) {
  const Eigen::Vector3d C(3.0, -2.0, 40.0);
  const Projection P = 2.5 * look_at_origin(C, Eigen::Vector3d::UnitY());
  EXPECT_LT((camera_centre(P) - C).norm(), 1e-9);
}

// ---- The procedural face's rolled lips ----

struct ProceduralFace {
  BlendshapeRig rig = make_procedural_face();
  RigDescription desc = annotate_procedural(rig);
  std::vector<Camera> cameras = synth::default_helmet_cameras(rig, desc);
  synth::SynthScene scene = synth::make_synth_scene(rig, desc, cameras, "procedural");
  ContourSetup setup = make_contour_setup(rig.neutral, rig.triangles, desc);
  Vertices pose(const std::map<std::string, double>& weights) const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.shape_count());
    for (const auto& [name, value] : weights) w[rig.find_shape(name)] = value;
    return rig.evaluate(w);
  }
};

const ProceduralFace& procedural_face() {
  static const ProceduralFace p;
  return p;
}

synth::SynthRenderers& renderers() {
  static synth::SynthRenderers gl;
  return gl;
}

// The noise-free curves the synth traces on `V`, per camera.
std::vector<synth::CameraFrameDebug> traced_curves(const ProceduralFace& p, const Vertices& V) {
  synth::SynthOptions o;
  o.noise_px = 0.0;
  o.dropout = 0.0;
  std::vector<synth::CameraFrameDebug> debug;
  synth::synthesize_frame(p.scene, V, 0, 0, o, renderers(), &debug);
  return debug;
}

// The distance (pixels) from `q` to the polyline.
double distance_to_polyline(const std::vector<Eigen::Vector2d>& curve, const Eigen::Vector2d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    const Eigen::Vector2d a = curve[i], ab = curve[i + 1] - a;
    const double f = ab.squaredNorm() > 0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + f * ab - q).norm());
  }
  return best;
}

// The lip_upper curve of camera c among the synth's noise-free traced curves.
const CurveTrack& upper_lip_curve(const std::vector<synth::CameraFrameDebug>& debug, size_t c) {
  for (const CurveTrack& t : debug[c].curves)
    if (t.contour == "lip_upper") return t;
  throw std::runtime_error("no lip_upper curve");
}

// Mean distance (pixels) from the projected interior vertices of candidate k's sub-chain for the
// curve's span to the traced curve.
double candidate_distance(const ProceduralFace& p, const Vertices& V, const Camera& camera, const CurveTrack& curve, int k) {
  const CandidateParameter& c = p.setup.contours.at(curve.contour)[static_cast<size_t>(k)];
  const std::array<int, 2> r = sub_chain_range(c.s, curve.span);
  double sum = 0.0;
  for (int i = r[0] + 1; i < r[1]; ++i)
    sum += distance_to_polyline(curve.points, project(camera.projection, V.row(c.vertices[static_cast<size_t>(i)]).transpose()));
  return sum / (r[1] - r[0] - 1);
}

// Rolling the upper lip in (out) moves its occluding contour to another edge loop: the choice follows,
// and the chosen loop is the one that lies on the outline the synth traces on a label render of that
// pose (nearest of all candidates, within 2 px), while the neutral's choice is far from it.
TEST(SolveContours, RolledUpperLipPicksTheCandidateOnTheTracedOutline) {
  const ProceduralFace& p = procedural_face();
  const int candidates = static_cast<int>(p.setup.contours.at("lip_upper").size());
  ASSERT_GE(candidates, 3);
  std::vector<int> neutral_choice;
  for (const auto& [label, pose] : std::vector<std::pair<std::string, std::map<std::string, double>>>{
           {"neutral", {}}, {"mouthRollUpper", {{"mouthRollUpper", 1.0}}}, {"mouthRollOutUpper", {{"mouthRollOutUpper", 1.0}}}}) {
    const Vertices V = p.pose(pose);
    const std::vector<synth::CameraFrameDebug> debug = traced_curves(p, V);
    ASSERT_EQ(debug.size(), p.cameras.size());
    for (size_t c = 0; c < p.cameras.size(); ++c) {
      const CurveTrack& curve = upper_lip_curve(debug, c);
      const int chosen = choose_candidate(p.setup, "lip_upper", V, camera_centre(p.cameras[c].projection), curve.span);
      ASSERT_GE(chosen, 0);
      const double chosen_px = candidate_distance(p, V, p.cameras[c], curve, chosen);
      EXPECT_LT(chosen_px, 2.0) << label << " camera " << c << " candidate " << chosen;
      for (int k = 0; k < candidates; ++k) {
        if (k == chosen) continue;
        EXPECT_LT(chosen_px, candidate_distance(p, V, p.cameras[c], curve, k)) << label << " camera " << c << " vs " << k;
      }
      if (label == "neutral") {
        neutral_choice.push_back(chosen);
      } else {
        EXPECT_NE(chosen, neutral_choice[c]) << label << " camera " << c;
        EXPECT_GT(candidate_distance(p, V, p.cameras[c], curve, neutral_choice[c]), 4.0) << label << " camera " << c;
      }
    }
  }
  // Rolled in is inward (towards the cavity, higher ring index) of neutral, rolled out outward.
  const Vertices in = p.pose({{"mouthRollUpper", 1.0}}), out = p.pose({{"mouthRollOutUpper", 1.0}});
  const Eigen::Vector3d C = camera_centre(p.cameras[0].projection);
  EXPECT_LT(choose_candidate(p.setup, "lip_upper", in, C, {0.5, 1.0}), neutral_choice[0]);
  EXPECT_GT(choose_candidate(p.setup, "lip_upper", out, C, {0.5, 1.0}), neutral_choice[0]);
}

// The whole frame, noise-free on the true mesh: every lip and lid curve of both cameras gives
// constraints whose targets lie within a few pixels of their vertices' projections (the chosen
// contour is where the curve is), and --fixed-contours uses the given candidate.
TEST(SolveContours, NoiseFreeFrameTargetsSitOnTheProjectedContour) {
  const ProceduralFace& p = procedural_face();
  const Vertices V = p.pose({{"mouthRollUpper", 1.0}});
  CaptureFrame frame;
  for (const synth::CameraFrameDebug& d : traced_curves(p, V)) frame.curves.insert(frame.curves.end(), d.curves.begin(), d.curves.end());
  ASSERT_EQ(frame.curves.size(), 8u);  // 2 cameras x (2 lips + 2 lids)
  const ContourCorrespondence cc = contour_correspondence(p.setup, p.cameras, frame, V, {});
  ASSERT_EQ(cc.report.size(), 8u);
  double worst = 0.0, sum = 0.0;
  for (const ContourPointConstraint& k : cc.points) {
    const double e = (project(p.cameras[static_cast<size_t>(k.camera)].projection, V.row(k.vertex).transpose()) - k.pixel).norm();
    worst = std::max(worst, e);
    // The target is on the traced curve of its contour and camera.
    for (const CurveTrack& t : frame.curves) {
      if (t.contour != k.contour || t.camera != p.cameras[static_cast<size_t>(k.camera)].name) continue;
      EXPECT_LT(distance_to_polyline(t.points, k.pixel), 1e-9);
    }
    sum += e;
    EXPECT_EQ(k.weight, 0.5);
  }
  std::printf("%zu constraints, mean %.3f px, worst %.3f px\n", cc.points.size(), sum / cc.points.size(), worst);
  // Measured: mean 0.76 px, worst 4.1 px. The traced curve stops a few pixels short of the mouth
  // corner (the tracer drops samples beyond it), the corner vertex goes to the curve's end (the end-point
  // rule) and the arc-length mapping spreads that slip along the half: errors grow linearly towards the
  // corner, along the curve (the targets themselves are on it, checked above).
  EXPECT_LT(sum / static_cast<double>(cc.points.size()), 1.5);
  EXPECT_LT(worst, 6.0);
  EXPECT_EQ(as_point_constraints(cc.points, p.cameras).size(), cc.points.size());

  ContourChoices fixed{{{"lip_upper", 0}, 3}};
  ContourOptions options;
  options.fixed = &fixed;
  const ContourCorrespondence f = contour_correspondence(p.setup, p.cameras, frame, V, cc.choices, options);
  for (const ContourChoiceReport& r : f.report) {
    if (r.contour == "lip_upper" && r.camera == 0) {
      EXPECT_TRUE(r.fixed && r.candidate == 3);
    } else {
      EXPECT_EQ(r.candidate, cc.choices.at({r.contour, r.camera}));
    }
  }

  // Lids on the eye: each 2D lid target lifted along its camera ray onto the sphere about the eye's
  // centre through its vertex, so it keeps the vertex's distance from the centre, projects onto the
  // 2D target and (noise-free, true mesh) lies near the vertex.
  const std::vector<LidPointConstraint> lids = eyelid_cornea_constraints(p.setup, p.desc, p.cameras, frame, V, cc.choices);
  ASSERT_GT(lids.size(), 20u);
  // (contour, vertex, camera) -> the 2D target (a lid's corner vertices are on both its chains)
  std::map<std::tuple<std::string, int, int>, Eigen::Vector2d> lid_pixels;
  for (const ContourPointConstraint& k : cc.points)
    if (k.contour.rfind("lid_", 0) == 0) lid_pixels[{k.contour, k.vertex, k.camera}] = k.pixel;
  double lid_worst = 0.0;
  for (const LidPointConstraint& l : lids) {
    const Cornea& eye = p.desc.eyes.at(l.contour.substr(l.contour.size() - 1));
    EXPECT_NEAR((l.target - eye.center).norm(), (V.row(l.vertex).transpose() - eye.center).norm(), 1e-9);
    auto px = lid_pixels.find({l.contour, l.vertex, l.camera});
    ASSERT_NE(px, lid_pixels.end()) << l.vertex;
    EXPECT_LT((project(p.cameras[static_cast<size_t>(l.camera)].projection, l.target) - px->second).norm(), 1e-6);
    lid_worst = std::max(lid_worst, (l.target - V.row(l.vertex).transpose()).norm());
  }
  std::printf("%zu lid constraints, worst %.3f rig units from their vertex\n", lids.size(), lid_worst);
  EXPECT_LT(lid_worst, 0.1);
}

// ---- Correspondence on known polylines ----

TEST(SolveContours, EndPointsGoToTheClosestCurvePointsAndTheInteriorByArcLength) {
  // Chain along y = 0 at x = 0, 1, 3, 6, 10; curve the line y = 1 from x = -2 to 12 (a kink-free
  // polyline of 3 points): the ends go to (0, 1) and (10, 1), the interior to x = 1, 3, 6.
  Eigen::MatrixXd chain(5, 2), curve(3, 2);
  chain << 0, 0, 1, 0, 3, 0, 6, 0, 10, 0;
  curve << -2, 1, 3, 1, 12, 1;
  const Eigen::MatrixXd t = arc_length_correspondence(chain, curve);
  for (int i = 0; i < 5; ++i) EXPECT_LT((t.row(i) - Eigen::RowVector2d(chain(i, 0), 1.0)).norm(), 1e-12) << i;

  // A bent curve (a half circle of radius 10 about (5, -3), 40 segments) and a wavy chain: the end
  // targets are the closest curve points (found here by dense sampling), the interior targets move
  // forward along the curve at arc length proportional to the chain's.
  const int n = 41;
  Eigen::MatrixXd arc(n, 2);
  for (int i = 0; i < n; ++i) {
    const double a = std::numbers::pi * (1.0 - i / (n - 1.0));
    arc.row(i) << 5 + 10 * std::cos(a), -3 + 10 * std::sin(a);
  }
  Eigen::MatrixXd wavy(12, 2);
  for (int i = 0; i < 12; ++i) wavy.row(i) << -1 + 1.1 * i + 0.2 * (i % 3), 4 + 0.5 * std::sin(i * 0.7) + 0.05 * i * i;
  const Eigen::MatrixXd w = arc_length_correspondence(wavy, arc);
  for (int end : {0, 11}) {
    Eigen::RowVector2d closest;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i + 1 < n; ++i)
      for (int k = 0; k <= 1000; ++k) {
        const Eigen::RowVector2d q = arc.row(i) + (arc.row(i + 1) - arc.row(i)) * (k / 1000.0);
        if ((q - wavy.row(end)).norm() < best) best = (q - wavy.row(end)).norm(), closest = q;
      }
    EXPECT_LT((w.row(end) - closest).norm(), 1e-3) << end;
  }
  // Arc length of each target along `arc` (targets lie on it): the angle from the start.
  auto arc_length_on_arc = [](const Eigen::RowVectorXd& q) { return 10.0 * (std::numbers::pi - std::atan2(q(1) + 3, q(0) - 5)); };
  std::vector<double> chain_len(12, 0.0);
  for (int i = 1; i < 12; ++i) chain_len[i] = chain_len[i - 1] + (wavy.row(i) - wavy.row(i - 1)).norm();
  const double a0 = arc_length_on_arc(w.row(0)), a1 = arc_length_on_arc(w.row(11));
  // The polyline is a chord approximation of the circle: the angle-based length differs from the
  // polyline's by at most the chord / arc ratio (1 - 0.0005 for 4.5 degree segments).
  for (int i = 1; i < 12; ++i) {
    EXPECT_GT(arc_length_on_arc(w.row(i)), arc_length_on_arc(w.row(i - 1))) << i;
    const double expected = a0 + (a1 - a0) * chain_len[i] / chain_len[11];
    EXPECT_NEAR(arc_length_on_arc(w.row(i)), expected, 0.05) << i;
    EXPECT_NEAR((w.row(i) - Eigen::RowVector2d(5, -3)).norm(), 10.0, 0.04) << i;  // on the polyline
  }
}

TEST(SolveContours, SpanHalfIsTheCornerToMiddleSubChain) {
  // 9 vertices along x, unevenly spaced; the middle (s = 0.5) is chain index 3, not the arc-length midpoint.
  Vertices neutral(9, 3);
  const double xs[9] = {0, 1, 2, 4, 5, 6, 7.5, 9, 10};
  for (int i = 0; i < 9; ++i) neutral.row(i) << xs[i], 0.0, 0.0;
  ContourCandidate c;
  c.vertices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  c.middle = 3;
  const std::vector<double> s = chain_parameter(neutral, c);
  const double expected[9] = {0, 0.125, 0.25, 0.5, 0.5 + 0.5 / 6, 0.5 + 1.0 / 6, 0.5 + 1.75 / 6, 0.5 + 2.5 / 6, 1.0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(s[static_cast<size_t>(i)], expected[i], 1e-12) << i;
  EXPECT_EQ(sub_chain_range(s, {0.0, 0.5}), (std::array<int, 2>{0, 3}));
  EXPECT_EQ(sub_chain_range(s, {0.5, 1.0}), (std::array<int, 2>{3, 8}));
  EXPECT_EQ(sub_chain_range(s, {0.0, 1.0}), (std::array<int, 2>{0, 8}));
  EXPECT_EQ(sub_chain_range(s, {0.3, 0.4}), (std::array<int, 2>{2, 3}));  // no vertex inside: the bracketing pair
  c.middle = -1;  // arc length over the whole chain
  const std::vector<double> a = chain_parameter(neutral, c);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(a[static_cast<size_t>(i)], xs[i] / 10.0, 1e-12) << i;
}

TEST(SolveContours, TiesGoToThePreviousChoiceThenTheLowestIndex) {
  const UvSphere sphere = uv_sphere(15, 32);
  RigDescription desc;
  Contour contour;
  for (int ring : {2, 5, 7}) contour.candidates.push_back({sphere.loop(ring), -1});
  desc.contours["lip_upper"] = contour;
  const ContourSetup setup = make_contour_setup(sphere.V, sphere.F, desc);
  const Eigen::Vector3d above(0, 0, 1000), side(1000, 0, 0);
  int count = -1;
  EXPECT_EQ(choose_candidate(setup, "lip_upper", sphere.V, above, {0, 1}, -1, &count), 2);  // the equator
  EXPECT_EQ(count, 32);
  EXPECT_EQ(choose_candidate(setup, "lip_upper", sphere.V, above, {0, 1}, 1), 2);
  EXPECT_EQ(choose_candidate(setup, "lip_upper", sphere.V, side, {0, 1}, -1, &count), 0);  // all 0: lowest
  EXPECT_EQ(count, 0);
  EXPECT_EQ(choose_candidate(setup, "lip_upper", sphere.V, side, {0, 1}, 1), 1);  // all 0: the previous
  EXPECT_EQ(choose_candidate(setup, "lid_upper_L", sphere.V, side, {0, 1}), -1);  // not described
}

// ---- Lids on the cornea ----

TEST(SolveEyelidCornea, RayThroughTheProjectedCentreHitsTheSphereFront) {
  const Eigen::Vector3d C(4.0, -3.0, 60.0);
  const Projection Q = 0.7 * look_at_origin(C, Eigen::Vector3d::UnitY());  // any positive scale
  const Cornea eye{Eigen::Vector3d(1.0, 2.0, 3.0), 1.2};
  const Eigen::Vector2d pixel = project(Q, eye.center);
  const CameraRay ray = camera_ray(Q, pixel);
  EXPECT_LT((ray.origin - C).norm(), 1e-9);
  EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-12);
  const std::optional<Eigen::Vector3d> X = cast_onto_sphere(ray, eye);
  ASSERT_TRUE(X.has_value());
  EXPECT_NEAR((*X - C).norm(), (C - eye.center).norm() - eye.radius, 1e-9);
  EXPECT_NEAR((*X - eye.center).norm(), eye.radius, 1e-9);
  EXPECT_LT((project(Q, *X) - pixel).norm(), 1e-6);

  // Any pixel whose ray crosses the sphere: the first hit, on the camera's side, projecting back to it.
  const Eigen::Vector2d off = project(Q, eye.center + Eigen::Vector3d(0.5, 0.4, 0.0));
  const std::optional<Eigen::Vector3d> Y = cast_onto_sphere(camera_ray(Q, off), eye);
  ASSERT_TRUE(Y.has_value());
  EXPECT_NEAR((*Y - eye.center).norm(), eye.radius, 1e-9);
  EXPECT_GT((*Y - eye.center).dot(C - eye.center), 0.0);
  EXPECT_LT((project(Q, *Y) - off).norm(), 1e-6);

  // Just outside the outline (5% of the radius): the nearest sphere point; far outside: skipped.
  const Eigen::Vector3d to_c = (C - eye.center).normalized();
  const Eigen::Vector3d across = to_c.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector2d grazing = project(Q, eye.center + 1.05 * eye.radius * across);
  const std::optional<Eigen::Vector3d> G = cast_onto_sphere(camera_ray(Q, grazing), eye, 0.1);
  ASSERT_TRUE(G.has_value());
  EXPECT_NEAR((*G - eye.center).norm(), eye.radius, 1e-9);
  EXPECT_FALSE(cast_onto_sphere(camera_ray(Q, grazing), eye, 0.01).has_value());
  EXPECT_FALSE(cast_onto_sphere(camera_ray(Q, project(Q, eye.center + 2.0 * eye.radius * across)), eye).has_value());
}

}  // namespace
