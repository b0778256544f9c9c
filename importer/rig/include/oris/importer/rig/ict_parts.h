// Pieces of the ICT-FaceKit preset (annotate_ict; synth labels ICT by them too): ICT's sub-mesh vertex ranges, the face
// region's openings, the edge-loop rings around them, and the marker sampler.
//
// ICT-FaceKit facts (README.upstream.md, measured on generic_neutral_mesh.obj): 26,719 vertices, units
// ~cm, +Z forward, +Y up, so the actor's left is +X. ICT's "left" sub-meshes lie at +X.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/core/mesh_topology.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer::ict {

// An inclusive vertex index range of one ICT sub-mesh.
struct VertexRange {
  int first = 0, last = -1;
  bool contains(int v) const { return v >= first && v <= last; }
  int size() const { return last - first + 1; }
};

inline constexpr int kVertexCount = 26719;
inline constexpr VertexRange kFace{0, 9408};
inline constexpr VertexRange kHeadNeck{9409, 11247};
inline constexpr VertexRange kMouthSocket{11248, 13293};
inline constexpr VertexRange kEyeSocketL{13294, 13677};
inline constexpr VertexRange kEyeSocketR{13678, 14061};
inline constexpr VertexRange kEyeballL{21451, 23020};  // sclera (21451..22220, with the cornea bulge) + iris
inline constexpr VertexRange kEyeballR{23021, 24590};

// Error messages name this as the "file": annotate_ict gets a rig, not a path.
inline const std::string kSource = "rig (ICT-FaceKit preset)";

// #V flags, 1 on the range.
std::vector<char> range_mask(int vertex_count, VertexRange range);

// The boundary loops of the face region (vertices 0..9408), each ordered along mesh edges.
struct FaceOpenings {
  std::vector<int> mouth;    // the mouth opening (74 vertices on ICT): the inner edge of the lips
  std::vector<int> eye_L;    // the +X eye opening (42): the lid margins' inner edge
  std::vector<int> eye_R;    // the -X eye opening (42)
  std::vector<int> outer;    // the outer border of the face region (203 with ICT's triangulated quads)
};
// Finds and identifies the four loops by position. Throws InputError when they are not there.
FaceOpenings find_face_openings(const BlendshapeRig& rig);

// One edge loop around an opening: offset 0 is the opening itself, offset -k the k-th loop into the
// socket behind it, +k the k-th loop out onto the face.
struct EdgeRing {
  int offset = 0;
  std::vector<int> cycle;  // ordered along mesh edges, closed (last connects to first)
};
// The loops around `opening` with offsets -inward..+outward, in the order 0, -1, +1, -2, +2, ...
// `face` and `socket` are the vertex sets the rings may walk on each side. Throws InputError when a
// loop cannot be traced.
std::vector<EdgeRing> rings_around_opening(const BlendshapeRig& rig, const CompressedRows& adjacency,
                                           const std::vector<int>& opening, const std::vector<char>& face,
                                           const std::vector<char>& socket, int inward, int outward,
                                           const std::string& what);

// A closed loop cut into its upper and lower chains at two corners, both chains running from the corner
// at -X to the corner at +X (s = 0 to 1) and sharing the two corner vertices.
struct SplitLoop {
  std::vector<int> upper, lower;
  int corner_minus_x = -1, corner_plus_x = -1;  // vertex indices
};
// Corners: the loop's vertices of least and greatest x; when `previous` (the corners of the neighbouring
// ring) is given and the extreme-x vertex is far from it, the loop vertex nearest the previous corner.
SplitLoop split_at_corners(const Vertices& V, const std::vector<int>& cycle, const SplitLoop* previous);

// Index in `chain` of the vertex with the least |x - x_middle|.
int middle_index(const Vertices& V, const std::vector<int>& chain, double x_middle);

// Where markers may not go and where the helmet cameras are. Rig units (ICT: cm).
struct MarkerRules {
  int count = 100;
  double mouth_band = 1.2;    // no marker this close to the mouth opening (the vermilion)
  double eye_band = 0.4;      // ... to the eye openings (the lid margins)
  double border_band = 1.0;   // ... to the face's outer border (it does not move)
  double min_facing = 0.5;    // cos(angle) between the normal and the direction to a camera
  double max_down = 0.5;      // no marker whose normal points down more than this (nostrils, under the chin)
  double max_depth = 6.0;     // no marker further than this behind the face's most forward point (the nose
                              // tip), in z: the front of the face, not the ears, the sides or the neck
};
// Farthest-point samples of the face region's triangle centroids that pass `rules`, are seen by at
// least one of the two default helmet cameras and are not hidden from straight ahead (+Z).
// Names m000, m001, ... Deterministic.
std::vector<MarkerPoint> sample_markers(const BlendshapeRig& rig, const FaceOpenings& openings, const MarkerRules& rules);

// Distance from p to the closed polyline through `loop`'s vertices. Rig units.
double distance_to_loop(const Vertices& V, const std::vector<int>& loop, const Eigen::Vector3d& p);

}  // namespace oris::importer::ict
