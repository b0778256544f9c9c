// annotate_ict: the ICT-FaceKit rig description derived from the mesh (docs/ict-annotation.md).
#include "oris/importer/rig/ict_annotation.h"

#include <algorithm>

#include "oris/importer/rig/ict_parts.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/mesh_topology.h"
#include "oris/importer/core/sphere_fit.h"

namespace oris::importer {

namespace {

using namespace ict;

// Candidate loops per contour: the opening, `inward` loops into the socket and `outward` onto the face.
constexpr int kLipInward = 2, kLipOutward = 10;
constexpr int kLidInward = 2, kLidOutward = 2;
// Region radii around the openings. Rig units (ICT: cm).
constexpr double kMouthRegionRadius = 2.5, kEyeRegionRadius = 1.5;

struct OpeningContours {
  Contour upper, lower;
  std::vector<int> socket_vertices;  // the socket loops that carry candidates, plus the anchor loop
  std::vector<int> anchor;           // the loop one deeper than the deepest candidate: held fixed
};

// Candidates from the loops around one opening, split at their corners into upper and lower chains.
// Rings come in the order 0, -1, +1, -2, +2, ...; each ring's corners are checked against those of its
// neighbour one step nearer the opening.
OpeningContours contours_around(const BlendshapeRig& rig, const CompressedRows& adjacency, const std::vector<int>& opening,
                                VertexRange socket, int inward, int outward, bool with_middle, const std::string& what) {
  const std::vector<char> face = range_mask(rig.vertex_count(), kFace);
  const std::vector<char> socket_mask = range_mask(rig.vertex_count(), socket);
  const std::vector<EdgeRing> rings =
      rings_around_opening(rig, adjacency, opening, face, socket_mask, inward + 1, outward, what);

  OpeningContours out;
  std::vector<SplitLoop> splits(rings.size());
  for (size_t i = 0; i < rings.size(); ++i) {
    const EdgeRing& ring = rings[i];
    if (ring.offset == -(inward + 1)) {  // the anchor: not a candidate
      out.anchor = ring.cycle;
      out.socket_vertices.insert(out.socket_vertices.end(), ring.cycle.begin(), ring.cycle.end());
      continue;
    }
    const SplitLoop* previous = nullptr;
    for (size_t j = 0; j < i; ++j)
      if (rings[j].offset == ring.offset - (ring.offset > 0 ? 1 : -1)) previous = &splits[j];
    splits[i] = split_at_corners(rig.neutral, ring.cycle, previous);
    const SplitLoop& split = splits[i];
    if (split.upper.size() < 2 || split.lower.size() < 2)
      throw InputError(kSource, "triangles", "expected the " + what + " loop " + std::to_string(ring.offset) +
                                                 " to have two corners apart in x");
    const double x_middle = 0.5 * (rig.neutral(split.corner_minus_x, 0) + rig.neutral(split.corner_plus_x, 0));
    ContourCandidate upper{split.upper, with_middle ? middle_index(rig.neutral, split.upper, x_middle) : -1};
    ContourCandidate lower{split.lower, with_middle ? middle_index(rig.neutral, split.lower, x_middle) : -1};
    out.upper.candidates.push_back(std::move(upper));
    out.lower.candidates.push_back(std::move(lower));
    if (ring.offset < 0) out.socket_vertices.insert(out.socket_vertices.end(), ring.cycle.begin(), ring.cycle.end());
  }
  return out;
}

// The sphere the lids slide on: ICT's lid margins (the eye openings) rest on the sclera, not on the
// cornea bulge, within 0.6 mm of a sphere fitted to the sclera behind the bulge, and up to 4 mm off a
// sphere fitted to the cornea (docs/ict-annotation.md). The eyeball's sclera is the first kScleraCount
// vertices of its range (the iris follows); the bulge is its most forward kBulge in z. Rig units are cm.
Cornea fit_eyeball(const Vertices& V, VertexRange eyeball, const std::string& eye) {
  constexpr int kScleraCount = 770;
  constexpr double kBulge = 0.4;
  const VertexRange sclera{eyeball.first, std::min(eyeball.last, eyeball.first + kScleraCount - 1)};
  double z_max = V(sclera.first, 2);
  for (int v = sclera.first; v <= sclera.last; ++v) z_max = std::max(z_max, V(v, 2));
  std::vector<int> behind_bulge;
  for (int v = sclera.first; v <= sclera.last; ++v)
    if (V(v, 2) < z_max - kBulge) behind_bulge.push_back(v);
  if (behind_bulge.size() < 100)
    throw InputError(kSource, "neutral", "expected the " + eye + " eyeball's sclera (vertices " +
                                             std::to_string(sclera.first) + ".." + std::to_string(sclera.last) +
                                             ") to reach more than 4 mm behind its front");
  const SphereFit fit = fit_sphere(V, behind_bulge);
  return Cornea{fit.center, fit.radius};
}

std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

RigDescription annotate_ict(const BlendshapeRig& rig) {
  if (rig.vertex_count() != kVertexCount)
    throw InputError(kSource, "neutral",
                     "expected ICT-FaceKit's " + std::to_string(kVertexCount) + " vertices, got " +
                         std::to_string(rig.vertex_count()));
  if (rig.triangles.rows() == 0 || rig.triangles.minCoeff() < 0 || rig.triangles.maxCoeff() >= rig.vertex_count())
    throw InputError(kSource, "triangles", "expected triangles indexing the 26719 vertices");
  const Vertices& V = rig.neutral;
  const CompressedRows adjacency = vertex_adjacency(rig.triangles, rig.vertex_count());
  const FaceOpenings openings = find_face_openings(rig);

  RigDescription desc;
  desc.unit_m = 0.01;
  desc.default_bounds = {0.0, 1.0};  // ARKit shapes are one-sided

  const OpeningContours lips =
      contours_around(rig, adjacency, openings.mouth, kMouthSocket, kLipInward, kLipOutward, true, "mouth");
  const OpeningContours lids_L =
      contours_around(rig, adjacency, openings.eye_L, kEyeSocketL, kLidInward, kLidOutward, false, "left eye");
  const OpeningContours lids_R =
      contours_around(rig, adjacency, openings.eye_R, kEyeSocketR, kLidInward, kLidOutward, false, "right eye");
  desc.contours["lip_upper"] = lips.upper;
  desc.contours["lip_lower"] = lips.lower;
  desc.contours["lid_upper_L"] = lids_L.upper;
  desc.contours["lid_lower_L"] = lids_L.lower;
  desc.contours["lid_upper_R"] = lids_R.upper;
  desc.contours["lid_lower_R"] = lids_R.lower;
  for (const char* name : {"lid_upper_L", "lid_lower_L"}) desc.contours[name].eye = "L";
  for (const char* name : {"lid_upper_R", "lid_lower_R"}) desc.contours[name].eye = "R";

  desc.eyes["L"] = fit_eyeball(V, kEyeballL, "left");
  desc.eyes["R"] = fit_eyeball(V, kEyeballR, "right");
  if (!(desc.eyes["L"].center.x() > 0.0) || !(desc.eyes["R"].center.x() < 0.0))
    throw InputError(kSource, "neutral", "expected ICT-FaceKit's left eyeball at +X and the right one at -X");

  // The deformable face: the face region and the socket loops that carry candidates. Held fixed: the
  // face's outer border and, in each socket, the loop just past the deepest candidate.
  std::vector<int> corrective;
  for (int v = kFace.first; v <= kFace.last; ++v) corrective.push_back(v);
  std::vector<int> fixed = openings.outer;
  for (const OpeningContours* c : {&lips, &lids_L, &lids_R}) {
    corrective.insert(corrective.end(), c->socket_vertices.begin(), c->socket_vertices.end());
    fixed.insert(fixed.end(), c->anchor.begin(), c->anchor.end());
  }
  desc.corrective_vertices = sorted_unique(std::move(corrective));
  desc.fixed_vertices = sorted_unique(std::move(fixed));

  std::vector<int>& face = desc.regions["face"];
  for (int v = kFace.first; v <= kFace.last; ++v) face.push_back(v);
  std::vector<int>& mouth = desc.regions["mouth"];
  std::vector<int>& eyes = desc.regions["eyes"];
  for (int v : *desc.corrective_vertices) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (distance_to_loop(V, openings.mouth, p) <= kMouthRegionRadius) mouth.push_back(v);
    if (distance_to_loop(V, openings.eye_L, p) <= kEyeRegionRadius ||
        distance_to_loop(V, openings.eye_R, p) <= kEyeRegionRadius)
      eyes.push_back(v);
  }

  desc.markers = sample_markers(rig, openings, MarkerRules{});
  return desc;
}

}  // namespace oris::importer
