// The procedural face rig (make_procedural_face) and its annotation (annotate_procedural): topology,
// orientation, the shapes' locality and behaviour, and the description's contours, markers and corneas.
#include "oris/importer/rig/procedural_face.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace {

using oris::importer::BlendshapeRig;
using oris::importer::RigDescription;

const BlendshapeRig& face() {
  static const BlendshapeRig rig = oris::importer::make_procedural_face();
  return rig;
}
const RigDescription& description() {
  static const RigDescription desc = oris::importer::annotate_procedural(face());
  return desc;
}

Eigen::Vector3d vertex(const oris::importer::Vertices& v, int i) { return v.row(i).transpose(); }

Eigen::VectorXd weights_with(const BlendshapeRig& rig, const std::string& name, double w) {
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(rig.shape_count());
  const int s = rig.find_shape(name);
  EXPECT_GE(s, 0) << name;
  if (s >= 0) weights[s] = w;
  return weights;
}

// Connected components of the triangle mesh: component id per vertex.
std::vector<int> components(const BlendshapeRig& rig) {
  std::vector<int> parent(static_cast<size_t>(rig.vertex_count()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (int t = 0; t < rig.triangles.rows(); ++t)
    for (int k = 1; k < 3; ++k) parent[static_cast<size_t>(find(rig.triangles(t, k)))] = find(rig.triangles(t, 0));
  std::vector<int> id(parent.size());
  for (size_t v = 0; v < parent.size(); ++v) id[v] = find(static_cast<int>(v));
  return id;
}

// Directed edge -> how many triangles use it in that direction.
std::map<std::pair<int, int>, int> directed_edges(const BlendshapeRig& rig, const std::vector<int>& triangles) {
  std::map<std::pair<int, int>, int> edges;
  for (int t : triangles)
    for (int k = 0; k < 3; ++k) ++edges[{rig.triangles(t, k), rig.triangles(t, (k + 1) % 3)}];
  return edges;
}

double signed_volume(const oris::importer::Vertices& v, const std::vector<std::array<int, 3>>& tris) {
  double vol = 0.0;
  for (const auto& t : tris) vol += vertex(v, t[0]).dot(vertex(v, t[1]).cross(vertex(v, t[2]))) / 6.0;
  return vol;
}

// The mesh split into its components: the skin (the largest) and the two eyeballs.
struct Parts {
  std::vector<int> skin_triangles;
  std::vector<std::vector<int>> eyeball_triangles;
  std::set<int> skin_vertices;
  std::vector<std::set<int>> eyeball_vertices;
};
Parts split_parts(const BlendshapeRig& rig) {
  const std::vector<int> id = components(rig);
  std::map<int, int> size;
  for (int c : id) ++size[c];
  int skin = -1;
  for (auto [c, n] : size)
    if (skin < 0 || n > size[skin]) skin = c;
  Parts parts;
  std::map<int, size_t> eyeball_index;
  for (int t = 0; t < rig.triangles.rows(); ++t) {
    const int c = id[static_cast<size_t>(rig.triangles(t, 0))];
    if (c == skin) {
      parts.skin_triangles.push_back(t);
      continue;
    }
    if (!eyeball_index.count(c)) {
      eyeball_index[c] = parts.eyeball_triangles.size();
      parts.eyeball_triangles.emplace_back();
      parts.eyeball_vertices.emplace_back();
    }
    parts.eyeball_triangles[eyeball_index[c]].push_back(t);
  }
  for (int v = 0; v < rig.vertex_count(); ++v) {
    if (id[static_cast<size_t>(v)] == skin) parts.skin_vertices.insert(v);
    else if (eyeball_index.count(id[static_cast<size_t>(v)])) parts.eyeball_vertices[eyeball_index[id[static_cast<size_t>(v)]]].insert(v);
  }
  return parts;
}

std::set<std::pair<int, int>> undirected_edges(const BlendshapeRig& rig) {
  std::set<std::pair<int, int>> edges;
  for (int t = 0; t < rig.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = rig.triangles(t, k), b = rig.triangles(t, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return edges;
}

const char* const kArkitNames[52] = {
    "browInnerUp", "browDown_L", "browDown_R", "browOuterUp_L", "browOuterUp_R", "eyeLookUp_L", "eyeLookUp_R",
    "eyeLookDown_L", "eyeLookDown_R", "eyeLookIn_L", "eyeLookIn_R", "eyeLookOut_L", "eyeLookOut_R", "eyeBlink_L",
    "eyeBlink_R", "eyeSquint_L", "eyeSquint_R", "eyeWide_L", "eyeWide_R", "cheekPuff", "cheekSquint_L",
    "cheekSquint_R", "noseSneer_L", "noseSneer_R", "jawOpen", "jawForward", "jawLeft", "jawRight", "mouthFunnel",
    "mouthPucker", "mouthLeft", "mouthRight", "mouthRollUpper", "mouthRollLower", "mouthShrugUpper",
    "mouthShrugLower", "mouthClose", "mouthSmile_L", "mouthSmile_R", "mouthFrown_L", "mouthFrown_R",
    "mouthDimple_L", "mouthDimple_R", "mouthUpperUp_L", "mouthUpperUp_R", "mouthLowerDown_L", "mouthLowerDown_R",
    "mouthPress_L", "mouthPress_R", "mouthStretch_L", "mouthStretch_R", "tongueOut"};

TEST(ProceduralFace, IsDeterministic) {
  const BlendshapeRig a = oris::importer::make_procedural_face(), b = oris::importer::make_procedural_face();
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_TRUE(a.neutral == b.neutral);
  EXPECT_TRUE(a.triangles == b.triangles);
  ASSERT_EQ(a.shape_names, b.shape_names);
  for (size_t s = 0; s < a.deltas.size(); ++s) EXPECT_TRUE(a.deltas[s] == b.deltas[s]) << a.shape_names[s];
}

TEST(ProceduralFace, HasThePapersScaleAndArkitNames) {
  const BlendshapeRig& rig = face();
  EXPECT_GE(rig.vertex_count(), 7000);
  EXPECT_LE(rig.vertex_count(), 8600);
  EXPECT_DOUBLE_EQ(rig.unit_m, 0.01);
  ASSERT_EQ(rig.shape_count(), 60);
  ASSERT_EQ(rig.deltas.size(), 60u);
  EXPECT_EQ(std::set<std::string>(rig.shape_names.begin(), rig.shape_names.end()).size(), 60u) << "names are unique";
  for (const char* name : kArkitNames) EXPECT_GE(rig.find_shape(name), 0) << name;
  EXPECT_TRUE(rig.neutral.allFinite());
  for (const auto& d : rig.deltas) {
    EXPECT_TRUE(d.allFinite());
    EXPECT_EQ(d.rows(), rig.vertex_count());
  }
  EXPECT_GE(rig.triangles.minCoeff(), 0);
  EXPECT_LT(rig.triangles.maxCoeff(), rig.vertex_count());
  // A human head in centimetres: about 23 cm tall, 15 cm wide, looking down +Z.
  const Eigen::Vector3d lo = rig.neutral.colwise().minCoeff(), hi = rig.neutral.colwise().maxCoeff();
  EXPECT_NEAR(hi.y() - lo.y(), 23.0, 1.5);
  EXPECT_NEAR(hi.x() - lo.x(), 15.0, 1.0);
  EXPECT_GT(hi.z(), -lo.z()) << "the face (nose) is on the +Z side";
}

TEST(ProceduralFace, SkinIsAClosedManifoldApartFromTheEyeOpenings) {
  const BlendshapeRig& rig = face();
  const Parts parts = split_parts(rig);
  ASSERT_EQ(parts.eyeball_triangles.size(), 2u) << "the skin and two eyeballs";

  // No degenerate or duplicate triangles anywhere.
  std::set<std::array<int, 3>> seen;
  for (int t = 0; t < rig.triangles.rows(); ++t) {
    std::array<int, 3> key = {rig.triangles(t, 0), rig.triangles(t, 1), rig.triangles(t, 2)};
    const Eigen::Vector3d a = vertex(rig.neutral, key[0]), b = vertex(rig.neutral, key[1]), c = vertex(rig.neutral, key[2]);
    EXPECT_GT((b - a).cross(c - a).norm() / 2, 1e-6) << "triangle " << t << " is degenerate";
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(seen.insert(key).second) << "triangle " << t << " is a duplicate";
  }

  // Every directed edge once (consistent orientation), every undirected edge in at most two triangles.
  const auto skin = directed_edges(rig, parts.skin_triangles);
  std::vector<std::pair<int, int>> boundary;
  for (const auto& [e, n] : skin) {
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " used twice in the same direction";
    if (!skin.count({e.second, e.first})) boundary.push_back(e);
  }
  // The boundary is exactly the two eye openings: two loops, each around an eyeball center.
  std::map<int, int> next;
  for (const auto& [a, b] : boundary) {
    EXPECT_FALSE(next.count(a)) << "boundary vertex " << a << " is not on a simple loop";
    next[a] = b;
  }
  std::set<int> visited;
  std::vector<std::vector<int>> loops;
  for (const auto& [start, unused] : next) {
    if (visited.count(start)) continue;
    std::vector<int> loop;
    for (int v = start; !visited.count(v); v = next.at(v)) {
      visited.insert(v);
      loop.push_back(v);
      ASSERT_TRUE(next.count(next.at(v)) || next.at(v) == start);
    }
    loops.push_back(loop);
  }
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& [side, cornea] : description().eyes) {
    int around = 0;
    for (const auto& loop : loops) {
      bool near = true;
      for (int v : loop) near = near && (vertex(rig.neutral, v) - cornea.center).norm() < 2.0 * cornea.radius;
      around += near;
    }
    EXPECT_EQ(around, 1) << "eye " << side;
  }

  // Outward orientation: the skin, its eye openings capped, encloses a positive volume (the head less
  // the mouth cavity), and so does each eyeball.
  std::vector<std::array<int, 3>> closed;
  for (int t : parts.skin_triangles) closed.push_back({rig.triangles(t, 0), rig.triangles(t, 1), rig.triangles(t, 2)});
  oris::importer::Vertices capped(rig.vertex_count() + 2, 3);
  capped.topRows(rig.vertex_count()) = rig.neutral;
  for (size_t l = 0; l < loops.size(); ++l) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int v : loops[l]) centroid += vertex(rig.neutral, v);
    const int c = rig.vertex_count() + static_cast<int>(l);
    capped.row(c) = (centroid / static_cast<double>(loops[l].size())).transpose();
    for (size_t i = 0; i < loops[l].size(); ++i) closed.push_back({loops[l][(i + 1) % loops[l].size()], loops[l][i], c});
  }
  const double head_volume = signed_volume(capped, closed);
  const double ellipsoid = 4.0 / 3.0 * M_PI * 7.5 * 11.5 * 9.8;
  EXPECT_GT(head_volume, 0.8 * ellipsoid);
  EXPECT_LT(head_volume, 1.2 * ellipsoid);
  for (const auto& eyeball : parts.eyeball_triangles) {
    std::vector<std::array<int, 3>> tris;
    for (int t : eyeball) tris.push_back({rig.triangles(t, 0), rig.triangles(t, 1), rig.triangles(t, 2)});
    const auto edges = directed_edges(rig, eyeball);
    for (const auto& [e, n] : edges) EXPECT_TRUE(n == 1 && edges.count({e.second, e.first})) << "eyeball is closed";
    const double r = description().eyes.at("L").radius;
    EXPECT_NEAR(signed_volume(rig.neutral, tris), 4.0 / 3.0 * M_PI * r * r * r, 0.1 * 4.0 / 3.0 * M_PI * r * r * r);
  }
}

TEST(ProceduralFace, EveryShapeIsNonzeroLocalAndDistinct) {
  const BlendshapeRig& rig = face();
  const Parts parts = split_parts(rig);
  const RigDescription& desc = description();
  for (int s = 0; s < rig.shape_count(); ++s) {
    const std::string& name = rig.shape_names[static_cast<size_t>(s)];
    const oris::importer::Vertices& d = rig.deltas[static_cast<size_t>(s)];
    const Eigen::VectorXd moved = d.rowwise().norm();
    EXPECT_GT(moved.maxCoeff(), 0.1) << name << " moves something by more than 1 mm";
    EXPECT_LT(moved.maxCoeff(), 5.0) << name;
    const long count = (moved.array() > 1e-6).count();
    EXPECT_LT(count, rig.vertex_count() / 4) << name << " is sparse";
    for (const auto& eyeball : parts.eyeball_vertices)
      for (int v : eyeball) EXPECT_EQ(moved[v], 0.0) << name << " moves eyeball vertex " << v;
    for (int v : desc.fixed_vertices) EXPECT_LT(moved[v], 1e-9) << name << " moves fixed vertex " << v;
    // A shape of one side moves mostly that side; the eyes' shapes move only their side.
    double x_weighted = 0.0;
    for (int v = 0; v < rig.vertex_count(); ++v) x_weighted += moved[v] * rig.neutral(v, 0);
    const bool left = name.ends_with("_L"), right = name.ends_with("_R");
    if (left) {
      EXPECT_GT(x_weighted, 0.0) << name;
    }
    if (right) {
      EXPECT_LT(x_weighted, 0.0) << name;
    }
    if ((left || right) && name.starts_with("eye")) {
      for (int v = 0; v < rig.vertex_count(); ++v)
        if (left ? rig.neutral(v, 0) < 0.0 : rig.neutral(v, 0) > 0.0) {
          EXPECT_LT(moved[v], 1e-9) << name << " vertex " << v;
        }
    }
    for (int t = 0; t < s; ++t)
      EXPECT_GT((d - rig.deltas[static_cast<size_t>(t)]).norm(), 0.05 * d.norm())
          << name << " duplicates " << rig.shape_names[static_cast<size_t>(t)];
  }
}

// For every vertex, the vertex at its mirror image (-x, y, z).
std::vector<int> mirror_map(const oris::importer::Vertices& v) {
  std::map<std::array<long, 3>, int> by_position;
  auto key = [](double x, double y, double z) {
    return std::array<long, 3>{std::lround(x * 1e5), std::lround(y * 1e5), std::lround(z * 1e5)};
  };
  for (int i = 0; i < v.rows(); ++i) by_position[key(v(i, 0), v(i, 1), v(i, 2))] = i;
  std::vector<int> mirror(static_cast<size_t>(v.rows()), -1);
  for (int i = 0; i < v.rows(); ++i) {
    auto it = by_position.find(key(-v(i, 0), v(i, 1), v(i, 2)));
    if (it != by_position.end()) mirror[static_cast<size_t>(i)] = it->second;
  }
  return mirror;
}

TEST(ProceduralFace, LeftAndRightShapesAreMirrorImages) {
  const BlendshapeRig& rig = face();
  const std::vector<int> mirror = mirror_map(rig.neutral);
  for (int i = 0; i < rig.vertex_count(); ++i) ASSERT_GE(mirror[static_cast<size_t>(i)], 0) << "vertex " << i << " has no mirror image";
  for (int s = 0; s < rig.shape_count(); ++s) {
    const std::string& name = rig.shape_names[static_cast<size_t>(s)];
    std::string other = name;
    if (name.ends_with("_L")) other.back() = 'R';
    else if (name.ends_with("_R")) other.back() = 'L';
    else if (name == "jawLeft" || name == "mouthLeft") other = name.substr(0, name.size() - 4) + "Right";
    else if (name == "jawRight" || name == "mouthRight") other = name.substr(0, name.size() - 5) + "Left";
    const int t = rig.find_shape(other);
    ASSERT_GE(t, 0) << other;
    const oris::importer::Vertices& a = rig.deltas[static_cast<size_t>(s)];
    const oris::importer::Vertices& b = rig.deltas[static_cast<size_t>(t)];
    double worst = 0.0;
    for (int i = 0; i < rig.vertex_count(); ++i) {
      const int j = mirror[static_cast<size_t>(i)];
      worst = std::max(worst, std::abs(a(i, 0) + b(j, 0)) + std::abs(a(i, 1) - b(j, 1)) + std::abs(a(i, 2) - b(j, 2)));
    }
    EXPECT_LT(worst, 1e-6) << name << " mirrored is " << other;
  }
}

TEST(ProceduralFace, LidsSlideOverTheEyeballs) {
  const BlendshapeRig& rig = face();
  const Parts parts = split_parts(rig);
  const RigDescription& desc = description();
  for (const char* name : {"eyeBlink_L", "eyeBlink_R", "eyeWide_L", "eyeSquint_R", "eyeLookDown_L", "eyeLookIn_R"}) {
    for (double w : {0.0, 0.5, 1.0}) {
      const oris::importer::Vertices v = rig.evaluate(weights_with(rig, name, w));
      for (const auto& [side, cornea] : desc.eyes)
        for (int i : parts.skin_vertices)
          ASSERT_GE((vertex(v, i) - cornea.center).norm(), cornea.radius) << name << " at " << w << ", vertex " << i;
    }
  }
  // A blink closes the lid: the upper lid's opening border comes down to the lower one's.
  for (const std::string side : {"L", "R"}) {
    const auto& upper = desc.contours.at("lid_upper_" + side).candidates[0];
    const auto& lower = desc.contours.at("lid_lower_" + side).candidates[0];
    auto gap = [&](const oris::importer::Vertices& v) {
      return v(upper.vertices[static_cast<size_t>(upper.middle)], 1) - v(lower.vertices[static_cast<size_t>(lower.middle)], 1);
    };
    EXPECT_GT(gap(rig.neutral), 0.6) << "the eye is open at rest";
    EXPECT_LT(std::abs(gap(rig.evaluate(weights_with(rig, "eyeBlink_" + side, 1.0)))), 0.1) << side;
  }
}

// Lowest point of the upper lip's candidates minus the highest of the lower lip's, at the middle.
double lip_gap(const oris::importer::Vertices& v, const RigDescription& desc) {
  double upper = 1e30, lower = -1e30;
  for (const auto& c : desc.contours.at("lip_upper").candidates) upper = std::min(upper, v(c.vertices[static_cast<size_t>(c.middle)], 1));
  for (const auto& c : desc.contours.at("lip_lower").candidates) lower = std::max(lower, v(c.vertices[static_cast<size_t>(c.middle)], 1));
  return upper - lower;
}

TEST(ProceduralFace, JawOpensTheMouthAndLipsMeetAtRest) {
  const BlendshapeRig& rig = face();
  const RigDescription& desc = description();
  EXPECT_GE(lip_gap(rig.neutral, desc), 0.0);
  EXPECT_LT(lip_gap(rig.neutral, desc), 0.1) << "lips touch at rest";
  EXPECT_GT(lip_gap(rig.evaluate(weights_with(rig, "jawOpen", 1.0)), desc), 1.0);
  EXPECT_GT(lip_gap(rig.evaluate(weights_with(rig, "jawOpen", 0.25)), desc), 0.2) << "a visible gap at jawOpen 0.25";
  // mouthClose undoes the opening of the lips.
  Eigen::VectorXd w = weights_with(rig, "jawOpen", 1.0);
  w[rig.find_shape("mouthClose")] = 1.0;
  EXPECT_LT(std::abs(lip_gap(rig.evaluate(w), desc)), 0.2);
  // The corners at about x = +-2.5 cm.
  const auto& edge = desc.contours.at("lip_upper").candidates;
  for (const auto& c : edge) {
    EXPECT_NEAR(rig.neutral(c.vertices.front(), 0), -2.5, 0.4);
    EXPECT_NEAR(rig.neutral(c.vertices.back(), 0), 2.5, 0.4);
  }
}

// Which candidate has the lowest (upper lip) or highest (lower lip) middle vertex.
int silhouette_candidate(const oris::importer::Vertices& v, const oris::importer::Contour& contour, bool upper) {
  int best = 0;
  for (size_t i = 0; i < contour.candidates.size(); ++i) {
    const auto& c = contour.candidates[i];
    const auto& b = contour.candidates[static_cast<size_t>(best)];
    const double y = v(c.vertices[static_cast<size_t>(c.middle)], 1), yb = v(b.vertices[static_cast<size_t>(b.middle)], 1);
    if (upper ? y < yb : y > yb) best = static_cast<int>(i);
  }
  return best;
}

TEST(ProceduralFace, RollingALipChangesWhichLoopIsItsEdge) {
  const BlendshapeRig& rig = face();
  const RigDescription& desc = description();
  const auto& upper = desc.contours.at("lip_upper");
  const auto& lower = desc.contours.at("lip_lower");
  const int upper_rest = silhouette_candidate(rig.neutral, upper, true);
  const int lower_rest = silhouette_candidate(rig.neutral, lower, false);
  EXPECT_NE(silhouette_candidate(rig.evaluate(weights_with(rig, "mouthRollUpper", 1.0)), upper, true), upper_rest);
  EXPECT_NE(silhouette_candidate(rig.evaluate(weights_with(rig, "mouthRollLower", 1.0)), lower, false), lower_rest);
  // Rolling in moves the lip's rest edge into the mouth (back, -Z).
  const auto& rest_edge = upper.candidates[static_cast<size_t>(upper_rest)];
  const int middle = rest_edge.vertices[static_cast<size_t>(rest_edge.middle)];
  EXPECT_LT(rig.evaluate(weights_with(rig, "mouthRollUpper", 1.0))(middle, 2), rig.neutral(middle, 2) - 0.2);
}

TEST(ProceduralFaceAnnotation, CandidatesAreEdgeChainsFromRightToLeft) {
  const BlendshapeRig& rig = face();
  const RigDescription& desc = description();
  const auto edges = undirected_edges(rig);
  ASSERT_EQ(desc.contours.size(), 6u);
  for (const auto& [name, contour] : desc.contours) {
    const bool lip = name.starts_with("lip");
    EXPECT_GE(contour.candidates.size(), lip ? 5u : 3u) << name;
    if (!lip) {
      EXPECT_EQ(contour.eye, name.substr(name.size() - 1)) << name;
    }
    const double center_x = lip ? 0.0 : desc.eyes.at(contour.eye).center.x();
    for (const auto& c : contour.candidates) {
      ASSERT_GE(c.vertices.size(), 5u) << name;
      for (size_t i = 0; i + 1 < c.vertices.size(); ++i) {
        const int a = c.vertices[i], b = c.vertices[i + 1];
        EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << name << ": " << a << "-" << b << " is not a mesh edge";
        EXPECT_LT(rig.neutral(a, 0), rig.neutral(b, 0)) << name << ": ordered from -X to +X";
      }
      ASSERT_GE(c.middle, 0) << name;
      EXPECT_NEAR(rig.neutral(c.vertices[static_cast<size_t>(c.middle)], 0), center_x, 1e-9) << name;
    }
  }
  // The lips' candidates meet at the mouth corners.
  const auto& up = desc.contours.at("lip_upper").candidates;
  const auto& lo = desc.contours.at("lip_lower").candidates;
  ASSERT_EQ(up.size(), lo.size());
  for (size_t i = 0; i < up.size(); ++i) {
    EXPECT_EQ(up[i].vertices.front(), lo[i].vertices.front());
    EXPECT_EQ(up[i].vertices.back(), lo[i].vertices.back());
  }
}

TEST(ProceduralFaceAnnotation, CorneasAreTheEyeballs) {
  const BlendshapeRig& rig = face();
  const Parts parts = split_parts(rig);
  const RigDescription& desc = description();
  ASSERT_EQ(desc.eyes.size(), 2u);
  EXPECT_GT(desc.eyes.at("L").center.x(), 1.0) << "actor's left is +X";
  EXPECT_LT(desc.eyes.at("R").center.x(), -1.0);
  for (const auto& eyeball : parts.eyeball_vertices) {
    const Eigen::Vector3d first = vertex(rig.neutral, *eyeball.begin());
    const oris::importer::Cornea& cornea = desc.eyes.at(first.x() > 0 ? "L" : "R");
    for (int v : eyeball) EXPECT_NEAR((vertex(rig.neutral, v) - cornea.center).norm(), cornea.radius, 1e-9);
  }
}

TEST(ProceduralFaceAnnotation, MarkersAreSpreadOverTheFrontOfTheFace) {
  const BlendshapeRig& rig = face();
  const RigDescription& desc = description();
  EXPECT_EQ(desc.mesh, "");
  EXPECT_DOUBLE_EQ(desc.unit_m, 0.01);
  EXPECT_EQ(desc.default_bounds, std::make_pair(0.0, 1.0));
  EXPECT_GE(desc.markers.size(), 90u);
  EXPECT_LE(desc.markers.size(), 110u);
  std::set<std::array<int, 3>> triangles;
  for (int t = 0; t < rig.triangles.rows(); ++t) {
    std::array<int, 3> key = {rig.triangles(t, 0), rig.triangles(t, 1), rig.triangles(t, 2)};
    std::sort(key.begin(), key.end());
    triangles.insert(key);
  }
  std::vector<Eigen::Vector3d> excluded;  // every lip and lid candidate vertex
  for (const auto& [name, contour] : desc.contours)
    for (const auto& c : contour.candidates)
      for (int v : c.vertices) excluded.push_back(vertex(rig.neutral, v));
  std::set<std::string> names;
  std::vector<Eigen::Vector3d> points;
  for (const auto& m : desc.markers) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    std::array<int, 3> key = m.vertices;
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(triangles.count(key)) << m.name << " is not on a mesh triangle";
    EXPECT_NEAR(m.weights[0] + m.weights[1] + m.weights[2], 1.0, 1e-12);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(m.weights[static_cast<size_t>(k)], 0.0);
      p += m.weights[static_cast<size_t>(k)] * vertex(rig.neutral, m.vertices[static_cast<size_t>(k)]);
    }
    EXPECT_GT(p.z(), 2.0) << m.name << " is on the front of the head";
    for (const Eigen::Vector3d& q : excluded) EXPECT_GT((p - q).norm(), 0.3) << m.name << " is on a lip or a lid";
    points.push_back(p);
  }
  // Spread: no two dots closer than 5 mm, and every dot has a neighbour within 3 cm.
  for (size_t i = 0; i < points.size(); ++i) {
    double nearest = 1e30;
    for (size_t j = 0; j < points.size(); ++j)
      if (i != j) nearest = std::min(nearest, (points[i] - points[j]).norm());
    EXPECT_GT(nearest, 0.5);
    EXPECT_LT(nearest, 3.0);
  }
  // Both sides of the face carry dots.
  const long left = std::count_if(points.begin(), points.end(), [](const Eigen::Vector3d& p) { return p.x() > 0.5; });
  const long right = std::count_if(points.begin(), points.end(), [](const Eigen::Vector3d& p) { return p.x() < -0.5; });
  EXPECT_GT(left, 30);
  EXPECT_GT(right, 30);
}

TEST(ProceduralFaceAnnotation, DescribesTheDeformableFace) {
  const BlendshapeRig& rig = face();
  const RigDescription& desc = description();
  ASSERT_TRUE(desc.corrective_vertices.has_value());
  const std::set<int> face_set(desc.corrective_vertices->begin(), desc.corrective_vertices->end());
  EXPECT_GT(face_set.size(), static_cast<size_t>(rig.vertex_count() / 3));
  EXPECT_LT(face_set.size(), static_cast<size_t>(rig.vertex_count()));
  EXPECT_GT(desc.fixed_vertices.size(), 40u);
  for (int v : desc.fixed_vertices) {
    EXPECT_TRUE(face_set.count(v)) << "fixed vertex " << v << " borders the face from inside";
    const Eigen::Vector3d p = vertex(rig.neutral, v);
    EXPECT_TRUE(p.y() > 6.5 || p.y() < -11.0 || p.z() < 3.0) << "fixed vertex " << v << " is off the features";
  }
  for (const char* region : {"face", "mouth", "eyes"}) {
    ASSERT_TRUE(desc.regions.count(region)) << region;
    EXPECT_FALSE(desc.regions.at(region).empty()) << region;
    for (int v : desc.regions.at(region)) EXPECT_TRUE(face_set.count(v)) << region;
  }
}

TEST(ProceduralFaceAnnotation, RejectsOtherRigs) {
  BlendshapeRig moved = face();
  moved.neutral(123, 1) += 0.05;
  EXPECT_THROW(oris::importer::annotate_procedural(moved), oris::importer::InputError);
  BlendshapeRig fewer = face();
  fewer.neutral.conservativeResize(fewer.vertex_count() - 1, 3);
  EXPECT_THROW(oris::importer::annotate_procedural(fewer), oris::importer::InputError);
  // Float32 rounding (a .glb round trip) is accepted.
  BlendshapeRig rounded = face();
  rounded.neutral = rounded.neutral.cast<float>().cast<double>();
  EXPECT_NO_THROW(oris::importer::annotate_procedural(rounded));
}

}  // namespace
