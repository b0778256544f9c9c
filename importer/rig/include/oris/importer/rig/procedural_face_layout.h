// The procedural face's construction, shared by its mesh, its blendshapes and its annotation
// and by synth's labels. Rig space: centimetres, +Y up, +Z forward (the face looks down +Z),
// actor's left = +X. Deterministic, no state. The vertex order and the rings: FaceLayout below.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "oris/importer/formats/blendshape_rig.h"

namespace oris::importer::procedural {

// Mouth rings, from the grid border inward: skin, the red of the lips over the lip edge, the inner
// lip, the cavity. The cavity's last ring is closed by one cap vertex.
inline constexpr int kMouthBorder = 0;      // the hole's border in the head grid
inline constexpr int kMouthSkin1 = 1;       // rings 1..3: skin between the border and the lips
inline constexpr int kMouthVermilion0 = 4;  // the vermilion border (the red of the lip starts here)
inline constexpr int kMouthVermilion1 = 5;
inline constexpr int kMouthVermilion2 = 6;  // the front of the lip
inline constexpr int kMouthVermilion3 = 7;
inline constexpr int kMouthVermilion4 = 8;
inline constexpr int kMouthLipEdge = 9;     // where the lips meet at rest
inline constexpr int kMouthInner1 = 10;
inline constexpr int kMouthInner2 = 11;
inline constexpr int kMouthInner3 = 12;
inline constexpr int kMouthInner4 = 13;
inline constexpr int kMouthCavity1 = 14;    // rings 14..18: the cavity behind the lips
inline constexpr int kMouthRingCount = 19;

// Eye rings, from the grid border inward: orbit skin, then the lid rings on the lid sphere, the last
// one the eye opening's border.
inline constexpr int kEyeBorder = 0;
inline constexpr int kEyeSkin1 = 1;       // rings 1..2: orbit skin
inline constexpr int kEyeLid0 = 3;        // rings 3..7 lie on spheres around the eyeball center
inline constexpr int kEyeLid1 = 4;
inline constexpr int kEyeLid2 = 5;
inline constexpr int kEyeMarginOuter = 6;  // the lid margin
inline constexpr int kEyeMarginInner = 7;  // the eye opening's border, closest to the eyeball
inline constexpr int kEyeRingCount = 8;

// The lids' elevation profile along the eye opening: 1 in the middle, 0 at the canthi (sigma in [-1, 1]
// from the -X canthus to the +X one). The lid rings and the lid shapes share it.
inline double lid_profile(double sigma) {
  const double t = 1.0 - sigma * sigma;
  return t <= 0.0 ? 0.0 : std::pow(t, 0.8);
}

enum class Part : std::uint8_t { kHead, kMouth, kMouthCap, kEye, kEyeball };

// What each vertex is, for the shapes and the annotation.
struct VertexInfo {
  Part part = Part::kHead;
  int ring = -1;        // mouth or eye ring (0 = the hole's border in the grid), -1 elsewhere
  int slot = -1;        // position in its ring, 0..ring_size-1
  double s = 0.5;       // along the ring's half: 0 at the -X corner, 1 at the +X corner
  bool upper = true;    // on the upper half of its ring (the two corners count as upper)
  int eye = -1;         // 0 = right eye (-X), 1 = left eye (+X), for eye rings and eyeballs
  int column = -1;      // head grid column and row, -1 off the grid
  int row = -1;
};

// A tube of rings around one opening.
struct RingSet {
  int ring_size = 0;                   // vertices per ring, even
  std::vector<std::vector<int>> rings; // ring -> ring_size vertex indices, in slot order
  // The ring's upper or lower half as a chain from the -X corner to the +X corner.
  std::vector<int> upper_chain(int ring) const;
  std::vector<int> lower_chain(int ring) const;
};

// The construction's constants, centimetres.
struct FaceDimensions {
  // The head: an ellipsoid around (0, head_center_y, 0) with features added along +Z on the front.
  double head_radius_x = 7.5, head_radius_y = 11.5, head_radius_z = 9.8, head_center_y = -1.5;
  double mouth_y = -5.8;            // the line where the lips meet
  double mouth_half_width = 2.5;    // the mouth corners at x = +-2.5
  double eye_x = 3.2, eye_y = 1.4;  // eyeball centers at (+-eye_x, eye_y, eye_z)
  double eyeball_radius = 1.25;
  double jaw_hinge_y = -1.2, jaw_hinge_z = 0.8;  // the jaw rotates about the X axis through here
};

// Vertex order:
//   [0, skin_count)                      the skin: one closed surface with two eye openings
//     head grid                          a latitude/longitude grid (columns x rows) with two poles, three
//                                        rectangular holes cut out (mouth, right eye, left eye)
//     mouth rings                        rings 1..kMouthRingCount-1 of the mouth tube (ring 0 is the
//                                        mouth hole's border in the grid), then the cavity's cap vertex
//     eye rings (R, then L)              rings 1..kEyeRingCount-1 (ring 0 is the eye hole's border)
//   [eyeball_begin[e], + eyeball_count)  eyeball e (0 = R, 1 = L), a closed sphere, rigid
//
// Every ring holds ring_size vertices in the same order: slot 0 at the -X corner, up over the upper
// half to slot ring_size/2 at the +X corner, back along the lower half. Consecutive rings are joined by
// quads, so every ring is a real edge loop of the mesh.
struct FaceLayout {
  FaceDimensions dims;
  Vertices neutral;      // #V x 3, cm
  Triangles triangles;   // #F x 3, CCW seen from outside (out of the flesh)
  std::vector<VertexInfo> info;  // #V

  int columns = 0, rows = 0;     // head grid size (columns wrap around)
  std::vector<int> grid_vertex;  // row * columns + column -> vertex, -1 inside a hole
  int pole_bottom = -1, pole_top = -1;
  std::vector<double> column_angle, row_angle;  // longitude (0 = front, + toward +X), latitude, radians

  RingSet mouth;
  std::array<RingSet, 2> eyes;   // 0 = R, 1 = L
  int mouth_cap = -1;

  int skin_count = 0;            // vertices [0, skin_count) are the skin
  int skin_triangle_count = 0;   // triangles [0, skin_triangle_count) are the skin's
  std::array<int, 2> eyeball_begin{};
  int eyeball_count = 0;         // vertices per eyeball
  std::array<Eigen::Vector3d, 2> eye_center;  // eyeball centers, cm
  std::array<double, kEyeRingCount> eye_ring_radius{};  // lid rings' distance to the eye center

  int vertex_count() const { return static_cast<int>(neutral.rows()); }

  // The head surface's depth at (x, y) on the front half (z of the ellipsoid plus the features).
  double head_z(double x, double y) const;
};

// The topology and the neutral. Deterministic.
FaceLayout build_face_layout();

// The 60 blendshapes, in order, with their names.
void build_face_shapes(const FaceLayout& layout, std::vector<std::string>& names, std::vector<Vertices>& deltas);

}  // namespace oris::importer::procedural
