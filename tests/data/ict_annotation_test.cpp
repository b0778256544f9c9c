// annotate_ict on the real ICT-FaceKit neutral (the unpacked OBJ from the data.unpack_ict fixture).
// The expectations come from ICT's own layout (README.upstream.md: face region = vertices 0..9408,
// eyeballs 21451..23020 (+X) and 23021..24590, +Y up, +Z forward, cm) and are recomputed here from the
// triangles without the library's topology code.
#include "oris/importer/rig/ict_annotation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/rig_obj_io.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

constexpr int kFaceLast = 9408;

std::string neutral_obj() { return oris::test::build_data_dir() + "/ict-facekit/FaceXModel/generic_neutral_mesh.obj"; }

struct Ict {
  oris::importer::BlendshapeRig rig;
  oris::importer::RigDescription desc;
  std::set<std::pair<int, int>> edges;             // every triangle side, (min, max)
  std::vector<std::set<int>> face_boundary;        // the face region's boundary components, by vertices
  std::set<int> mouth, eye_L, eye_R, outer;        // ... identified
};

std::pair<int, int> edge(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

Eigen::Vector3d position(const Ict& ict, int v) { return ict.rig.neutral.row(v).transpose(); }

Eigen::Vector3d centroid(const Ict& ict, const std::set<int>& vs) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : vs) c += position(ict, v);
  return c / static_cast<double>(vs.size());
}

const Ict& ict() {
  static const Ict loaded = [] {
    Ict out;
    const oris::importer::ObjMesh mesh = oris::importer::load_obj(neutral_obj());
    out.rig.neutral = mesh.positions;
    out.rig.triangles = mesh.triangles;
    out.rig.unit_m = 0.01;
    out.desc = oris::importer::annotate_ict(out.rig);
    // Edges, and the face region's boundary: sides of exactly one triangle among the face's triangles.
    std::map<std::pair<int, int>, int> face_side_count;
    const oris::importer::Triangles& F = out.rig.triangles;
    for (int t = 0; t < F.rows(); ++t) {
      const bool in_face = F(t, 0) <= kFaceLast && F(t, 1) <= kFaceLast && F(t, 2) <= kFaceLast;
      for (int k = 0; k < 3; ++k) {
        out.edges.insert(edge(F(t, k), F(t, (k + 1) % 3)));
        if (in_face) ++face_side_count[edge(F(t, k), F(t, (k + 1) % 3))];
      }
    }
    // Connected components of the boundary edges (union-find).
    std::map<int, int> parent;
    auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const auto& [e, count] : face_side_count)
      if (count == 1) {
        parent.try_emplace(e.first, e.first);
        parent.try_emplace(e.second, e.second);
        parent[find(e.first)] = find(e.second);
      }
    std::map<int, std::set<int>> components;
    for (const auto& [v, p] : parent) components[find(v)].insert(v);
    for (auto& [root, vs] : components) out.face_boundary.push_back(vs);
    std::sort(out.face_boundary.begin(), out.face_boundary.end(),
              [](const auto& a, const auto& b) { return a.size() > b.size(); });
    if (out.face_boundary.size() == 4) {
      out.outer = out.face_boundary[0];
      std::vector<std::set<int>> openings(out.face_boundary.begin() + 1, out.face_boundary.end());
      std::sort(openings.begin(), openings.end(),
                [&](const auto& a, const auto& b) { return centroid(out, a).y() < centroid(out, b).y(); });
      out.mouth = openings[0];
      const bool first_left = centroid(out, openings[1]).x() > 0.0;
      out.eye_L = first_left ? openings[1] : openings[2];
      out.eye_R = first_left ? openings[2] : openings[1];
    }
    return out;
  }();
  return loaded;
}

// The mesh edges between vertices of one face opening (its loop as a set of vertices).
std::vector<std::pair<int, int>> opening_edges(const Ict& data, const std::set<int>& opening) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : data.edges)
    if (opening.count(a) && opening.count(b)) out.emplace_back(a, b);
  return out;
}

// Distance from p to the nearest of `edges`. cm.
double distance_to_edges(const Ict& data, const std::vector<std::pair<int, int>>& edges, const Eigen::Vector3d& p) {
  double best = 1e30;
  for (const auto& [a, b] : edges) {
    const Eigen::Vector3d pa = position(data, a), ab = position(data, b) - pa;
    const double t = std::clamp((p - pa).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (pa + t * ab - p).norm());
  }
  return best;
}

Eigen::Vector3d marker_position(const Ict& data, const oris::importer::MarkerPoint& m) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p += m.weights[static_cast<size_t>(k)] * position(data, m.vertices[static_cast<size_t>(k)]);
  return p;
}

TEST(IctAnnotation, FaceRegionHasTheFourKnownLoops) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  ASSERT_EQ(data.rig.vertex_count(), 26719);
  ASSERT_EQ(data.face_boundary.size(), 4u);
  EXPECT_EQ(data.mouth.size(), 74u);
  EXPECT_EQ(data.eye_L.size(), 42u);
  EXPECT_EQ(data.eye_R.size(), 42u);
  // 204 on ICT's quads; one border quad (7529, 8152, 10647, 7548) is split so that 7529 falls inside.
  EXPECT_TRUE(data.outer.size() == 203u || data.outer.size() == 204u) << data.outer.size();
}

TEST(IctAnnotation, AllSixContoursWithEnoughCandidates) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const oris::importer::RigDescription& d = ict().desc;
  for (const char* name : oris::importer::kContourNames) ASSERT_TRUE(d.contours.count(name)) << name;
  EXPECT_GE(d.contours.at("lip_upper").candidates.size(), 5u);
  EXPECT_EQ(d.contours.at("lip_upper").candidates.size(), d.contours.at("lip_lower").candidates.size());
  for (const char* name : {"lid_upper_L", "lid_lower_L", "lid_upper_R", "lid_lower_R"})
    EXPECT_GE(d.contours.at(name).candidates.size(), 3u) << name;
  EXPECT_EQ(d.contours.at("lip_upper").eye, "");
  EXPECT_EQ(d.contours.at("lid_upper_L").eye, "L");
  EXPECT_EQ(d.contours.at("lid_lower_L").eye, "L");
  EXPECT_EQ(d.contours.at("lid_upper_R").eye, "R");
  EXPECT_EQ(d.contours.at("lid_lower_R").eye, "R");
}

TEST(IctAnnotation, CandidatesFollowMeshEdgesFromMinusXToPlusX) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  for (const auto& [name, contour] : data.desc.contours)
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      const std::vector<int>& chain = contour.candidates[c].vertices;
      ASSERT_GE(chain.size(), 3u) << name << "[" << c << "]";
      EXPECT_EQ(std::set<int>(chain.begin(), chain.end()).size(), chain.size()) << name << "[" << c << "] repeats";
      for (size_t i = 0; i + 1 < chain.size(); ++i)
        EXPECT_TRUE(data.edges.count(edge(chain[i], chain[i + 1]))) << name << "[" << c << "] step " << i;
      // s = 0 at the actor-right (-X) end: the ends are the chain's extremes in x.
      const double x0 = data.rig.neutral(chain.front(), 0), x1 = data.rig.neutral(chain.back(), 0);
      EXPECT_LT(x0, x1) << name << "[" << c << "]";
      for (int v : chain) {
        EXPECT_GE(data.rig.neutral(v, 0), x0 - 1e-9) << name << "[" << c << "]";
        EXPECT_LE(data.rig.neutral(v, 0), x1 + 1e-9) << name << "[" << c << "]";
      }
      if (name.rfind("lip", 0) == 0) {
        EXPECT_LT(x0, 0.0);
        EXPECT_GT(x1, 0.0);
      } else {
        const double side = contour.eye == "L" ? 1.0 : -1.0;  // the actor's left eye is at +X
        EXPECT_GT(side * x0, 0.0) << name;
        EXPECT_GT(side * x1, 0.0) << name;
      }
    }
}

TEST(IctAnnotation, UpperAndLowerChainsShareTheirCornersAndLieAboveAndBelow) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  for (const auto& [upper_name, lower_name] : std::vector<std::pair<std::string, std::string>>{
           {"lip_upper", "lip_lower"}, {"lid_upper_L", "lid_lower_L"}, {"lid_upper_R", "lid_lower_R"}}) {
    const auto& upper = data.desc.contours.at(upper_name).candidates;
    const auto& lower = data.desc.contours.at(lower_name).candidates;
    ASSERT_EQ(upper.size(), lower.size());
    for (size_t c = 0; c < upper.size(); ++c) {
      EXPECT_EQ(upper[c].vertices.front(), lower[c].vertices.front()) << upper_name << "[" << c << "]";
      EXPECT_EQ(upper[c].vertices.back(), lower[c].vertices.back()) << upper_name << "[" << c << "]";
      // Together the two chains close one loop: no vertex but the corners in both.
      std::set<int> both(upper[c].vertices.begin(), upper[c].vertices.end());
      both.insert(lower[c].vertices.begin(), lower[c].vertices.end());
      EXPECT_EQ(both.size(), upper[c].vertices.size() + lower[c].vertices.size() - 2);
      auto mean_y = [&](const std::vector<int>& chain) {
        double y = 0.0;
        for (int v : chain) y += data.rig.neutral(v, 1);
        return y / static_cast<double>(chain.size());
      };
      EXPECT_GT(mean_y(upper[c].vertices), mean_y(lower[c].vertices)) << upper_name << "[" << c << "]";
    }
    // The corners of all candidates stay together: within 0.5 cm of candidate 0's.
    for (size_t c = 1; c < upper.size(); ++c) {
      EXPECT_LT((position(data, upper[c].vertices.front()) - position(data, upper[0].vertices.front())).norm(), 0.5);
      EXPECT_LT((position(data, upper[c].vertices.back()) - position(data, upper[0].vertices.back())).norm(), 0.5);
    }
  }
}

TEST(IctAnnotation, LipMiddlesSitOnTheMidline) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  for (const char* name : {"lip_upper", "lip_lower"})
    for (const auto& candidate : data.desc.contours.at(name).candidates) {
      ASSERT_GE(candidate.middle, 1);
      ASSERT_LT(candidate.middle, static_cast<int>(candidate.vertices.size()) - 1);
      const double width = data.rig.neutral(candidate.vertices.back(), 0) - data.rig.neutral(candidate.vertices.front(), 0);
      EXPECT_LT(std::abs(data.rig.neutral(candidate.vertices[static_cast<size_t>(candidate.middle)], 0)), 0.02 * width)
          << name;
    }
}

TEST(IctAnnotation, FirstLipCandidateIsTheMouthOpeningLoop) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  const auto& upper = data.desc.contours.at("lip_upper").candidates.front().vertices;
  const auto& lower = data.desc.contours.at("lip_lower").candidates.front().vertices;
  std::set<int> loop(upper.begin(), upper.end());
  loop.insert(lower.begin(), lower.end());
  EXPECT_EQ(loop, data.mouth);
  EXPECT_EQ(upper.size() + lower.size(), 74u + 2u);
  // The lids' first candidates are the eye openings.
  for (const auto& [eye, opening] : {std::pair{"L", data.eye_L}, std::pair{"R", data.eye_R}}) {
    const auto& up = data.desc.contours.at(std::string("lid_upper_") + eye).candidates.front().vertices;
    const auto& low = data.desc.contours.at(std::string("lid_lower_") + eye).candidates.front().vertices;
    std::set<int> lids(up.begin(), up.end());
    lids.insert(low.begin(), low.end());
    EXPECT_EQ(lids, opening) << eye;
  }
}

TEST(IctAnnotation, EyeSpheresCarryTheLidMargins) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  const std::map<std::string, std::pair<int, int>> eyeballs = {{"L", {21451, 23020}}, {"R", {23021, 24590}}};
  for (const auto& [eye, range] : eyeballs) {
    ASSERT_TRUE(data.desc.eyes.count(eye)) << eye;
    const oris::importer::Cornea& sphere = data.desc.eyes.at(eye);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
    for (int v = range.first; v <= range.second; ++v) {
      lo = lo.cwiseMin(position(data, v));
      hi = hi.cwiseMax(position(data, v));
    }
    // The eyeball's own sphere, not the cornea's: centred in the eyeball's bounding box in x and y,
    // its radius about half the eyeball's height, and the cornea bulging out of it at the front.
    const double half_height = 0.5 * (hi.y() - lo.y());
    EXPECT_EQ(sphere.center.x() > 0.0, eye == "L");
    EXPECT_NEAR(sphere.center.x(), 0.5 * (lo.x() + hi.x()), 0.2) << eye;
    EXPECT_NEAR(sphere.center.y(), 0.5 * (lo.y() + hi.y()), 0.2) << eye;
    EXPECT_GE(sphere.radius, 0.8 * half_height) << eye;
    EXPECT_LE(sphere.radius, 1.2 * half_height) << eye;
    EXPECT_LT(sphere.center.z() + sphere.radius, hi.z() - 0.05) << eye;
    // The lid margins (the eye opening: the lid candidates' first loops) rest on it: every vertex
    // within 1 mm, RMS under 0.5 mm.
    std::set<int> margin;
    for (const char* lid : {"lid_upper_", "lid_lower_"}) {
      const auto& chain = data.desc.contours.at(lid + eye).candidates.front().vertices;
      margin.insert(chain.begin(), chain.end());
    }
    ASSERT_GT(margin.size(), 20u);
    double sum = 0.0, worst = 0.0;
    for (int v : margin) {
      const double r = (position(data, v) - sphere.center).norm() - sphere.radius;
      sum += r * r;
      worst = std::max(worst, std::abs(r));
    }
    const double rms = std::sqrt(sum / static_cast<double>(margin.size()));
    std::printf("eye %s: centre (%.4f, %.4f, %.4f) radius %.4f cm, lid margin off it: RMS %.4f cm, worst %.4f cm\n",
                eye.c_str(), sphere.center.x(), sphere.center.y(), sphere.center.z(), sphere.radius, rms, worst);
    EXPECT_LT(rms, 0.05) << eye;
    EXPECT_LT(worst, 0.1) << eye;
  }
}

TEST(IctAnnotation, MarkersAreSpreadOverTheVisibleSkin) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  const auto& markers = data.desc.markers;
  EXPECT_GE(markers.size(), 80u);
  EXPECT_LE(markers.size(), 120u);
  std::set<std::string> names;
  std::vector<Eigen::Vector3d> points;
  std::set<std::array<int, 3>> triangles;
  for (int t = 0; t < data.rig.triangles.rows(); ++t)
    triangles.insert({data.rig.triangles(t, 0), data.rig.triangles(t, 1), data.rig.triangles(t, 2)});
  double nose_tip = -1e30;
  for (int v = 0; v <= kFaceLast; ++v) nose_tip = std::max(nose_tip, data.rig.neutral(v, 2));
  const auto mouth = opening_edges(data, data.mouth), eye_L = opening_edges(data, data.eye_L),
             eye_R = opening_edges(data, data.eye_R);
  for (size_t i = 0; i < markers.size(); ++i) {
    const oris::importer::MarkerPoint& m = markers[i];
    char expected[16];
    std::snprintf(expected, sizeof expected, "m%03d", static_cast<int>(i % 1000));
    EXPECT_EQ(m.name, expected);
    names.insert(m.name);
    EXPECT_TRUE(triangles.count(m.vertices)) << m.name << " is not on a mesh triangle";
    double sum = 0.0;
    for (double w : m.weights) {
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, 1.0);
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << m.name;
    for (int v : m.vertices) EXPECT_LE(v, kFaceLast) << m.name << " is not on the face region";
    const Eigen::Vector3d p = marker_position(data, m);
    EXPECT_GE(distance_to_edges(data, mouth, p), 1.2) << m.name << " is on the lips";
    EXPECT_GE(distance_to_edges(data, eye_L, p), 0.4) << m.name << " is on a lid margin";
    EXPECT_GE(distance_to_edges(data, eye_R, p), 0.4) << m.name << " is on a lid margin";
    EXPECT_GE(p.z(), nose_tip - 6.0) << m.name << " is off the front of the face";
    points.push_back(p);
  }
  EXPECT_EQ(names.size(), markers.size());
  double min_distance = 1e30, mean_nearest = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    double nearest = 1e30;
    for (size_t j = 0; j < points.size(); ++j)
      if (j != i) nearest = std::min(nearest, (points[i] - points[j]).norm());
    min_distance = std::min(min_distance, nearest);
    mean_nearest += nearest / static_cast<double>(points.size());
  }
  std::printf("%zu markers: min pairwise distance %.3f cm, mean nearest-neighbour distance %.3f cm\n", markers.size(),
              min_distance, mean_nearest);
  // 100 dots evenly over ~250 cm^2 of front skin are ~1.5 cm apart; a clump would show as a small minimum.
  EXPECT_GT(min_distance, 0.8);
}

TEST(IctAnnotation, FixedBorderCorrectiveAndRegions) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  const oris::importer::RigDescription& d = data.desc;
  const std::set<int> fixed(d.fixed_vertices.begin(), d.fixed_vertices.end());
  EXPECT_EQ(fixed.size(), d.fixed_vertices.size());
  for (int v : data.outer) EXPECT_TRUE(fixed.count(v)) << "outer border vertex " << v << " not fixed";
  // No candidate vertex is held fixed: the contours must be free to move.
  for (const auto& [name, contour] : d.contours)
    for (const auto& candidate : contour.candidates)
      for (int v : candidate.vertices) EXPECT_FALSE(fixed.count(v)) << name << " vertex " << v << " is fixed";
  ASSERT_TRUE(d.corrective_vertices.has_value());
  const std::set<int> corrective(d.corrective_vertices->begin(), d.corrective_vertices->end());
  for (int v = 0; v <= kFaceLast; ++v) ASSERT_TRUE(corrective.count(v)) << v;
  for (int v : fixed) EXPECT_TRUE(corrective.count(v)) << v;
  for (const auto& [name, contour] : d.contours)
    for (const auto& candidate : contour.candidates)
      for (int v : candidate.vertices) EXPECT_TRUE(corrective.count(v)) << name << " vertex " << v;
  ASSERT_TRUE(d.regions.count("face") && d.regions.count("mouth") && d.regions.count("eyes"));
  EXPECT_EQ(d.regions.at("face").size(), static_cast<size_t>(kFaceLast + 1));
  for (const char* region : {"mouth", "eyes"}) {
    EXPECT_GT(d.regions.at(region).size(), 100u) << region;
    for (int v : d.regions.at(region)) EXPECT_TRUE(corrective.count(v)) << region;
  }
  for (int v : data.mouth) EXPECT_TRUE(std::binary_search(d.regions.at("mouth").begin(), d.regions.at("mouth").end(), v));
  for (int v : data.eye_L) EXPECT_TRUE(std::binary_search(d.regions.at("eyes").begin(), d.regions.at("eyes").end(), v));
  EXPECT_EQ(d.default_bounds, (std::pair<double, double>{0.0, 1.0}));
  EXPECT_DOUBLE_EQ(d.unit_m, 0.01);
}

TEST(IctAnnotation, IsDeterministic) {
  ORIS_REQUIRE_PATH(neutral_obj());
  const Ict& data = ict();
  const oris::importer::RigDescription again = oris::importer::annotate_ict(data.rig);
  const oris::importer::RigDescription& first = data.desc;
  ASSERT_EQ(again.markers.size(), first.markers.size());
  for (size_t i = 0; i < first.markers.size(); ++i) {
    EXPECT_EQ(again.markers[i].name, first.markers[i].name);
    EXPECT_EQ(again.markers[i].vertices, first.markers[i].vertices);
    EXPECT_EQ(again.markers[i].weights, first.markers[i].weights);
  }
  ASSERT_EQ(again.contours.size(), first.contours.size());
  for (const auto& [name, contour] : first.contours) {
    ASSERT_EQ(again.contours.at(name).candidates.size(), contour.candidates.size());
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      EXPECT_EQ(again.contours.at(name).candidates[c].vertices, contour.candidates[c].vertices);
      EXPECT_EQ(again.contours.at(name).candidates[c].middle, contour.candidates[c].middle);
    }
  }
  for (const auto& [eye, cornea] : first.eyes) {
    EXPECT_EQ(again.eyes.at(eye).center, cornea.center);
    EXPECT_EQ(again.eyes.at(eye).radius, cornea.radius);
  }
  EXPECT_EQ(again.fixed_vertices, first.fixed_vertices);
  EXPECT_EQ(again.corrective_vertices, first.corrective_vertices);
  EXPECT_EQ(again.regions, first.regions);
}

TEST(IctAnnotation, RejectsAMeshWithoutIctTopology) {
  ORIS_REQUIRE_PATH(neutral_obj());
  oris::importer::BlendshapeRig rig = ict().rig;
  // The face's triangles gone: no mouth or eye openings to find.
  std::vector<int> kept;
  for (int t = 0; t < rig.triangles.rows(); ++t)
    if (rig.triangles.row(t).minCoeff() > kFaceLast) kept.push_back(t);
  oris::importer::Triangles F(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = rig.triangles.row(kept[i]);
  rig.triangles = F;
  EXPECT_THROW(oris::importer::annotate_ict(rig), oris::importer::InputError);
}

}  // namespace
