// Which part of the face each triangle of a rig is, for the synthetic capture's label buffer
// (oris::render::FaceLabel): skin, upper and lower lip, upper and lower lid, eyeball, mouth interior,
// teeth. Curves are traced on these labels the way a roto artist traces the picture (curve_tracing.h).
//
// One labeler per preset, each read off what the preset's construction or sub-meshes say:
// - procedural (the embedded face, procedural_face_layout.h): the red of the lips is the mouth tube from
//   the vermilion border (ring 4) in over the lip edge (ring 9) to the second inner ring (ring 11), the
//   upper or lower half of the tube; rings 11..18 and the cap are the mouth interior; the lids are the
//   eye tubes from the first lid ring (ring 3) to the eye opening; the eyeball spheres are eyeballs.
// - ict (ICT-FaceKit, 26,719 vertices): the face mesh within 1 cm of the mouth opening and the mouth
//   socket's loops that carry lip candidates are lips, the rest of the mouth socket and the gums and
//   tongue are mouth interior, teeth are teeth, the eyeballs eyeballs; the face mesh within 0.6 cm of an
//   eye opening and the eye sockets are lids. Upper or lower: the side of the opening (its upper or lower
//   chain) nearest along mesh edges through the lip (lid) vertices. Lacrimal fluid, eye blend, eye
//   occlusion and eyelashes are not rendered (they are transparent overlays or hair).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "oris/importer/blendshape_rig.h"
#include "oris/importer/rig_description.h"
#include "oris/render/face_labels.h"
#include "oris/render/mesh_types.h"

namespace oris::synth {

inline constexpr std::uint8_t kNotRendered = 255;  // a triangle label: left out of every render

// The ends and middle of one traced outline as rig vertices: the vertices where a roto artist puts
// s = 0 (the actor-right corner), s = 0.5 and s = 1 on the picture.
struct OutlineEnds {
  int corner_minus_x = -1;  // s = 0
  int corner_plus_x = -1;   // s = 1
  int middle = -1;          // s = 0.5 (lips), -1 for lids
  std::vector<int> chain;   // the outline's edge loop on the mesh, from corner_minus_x to corner_plus_x
  int middle_index = -1;    // chain[middle_index] == middle; -1 for lids
};

struct FaceLabeling {
  std::string preset;                    // "procedural" or "ict"
  render::TriangleLabels labels;         // #F: a FaceLabel value, or kNotRendered
  render::MeshTriangles rendered;        // the triangles to render (labels != kNotRendered), #R x 3
  render::TriangleLabels rendered_labels;  // #R
  std::map<std::string, OutlineEnds> outlines;  // per contour name (kContourNames) the rig has
};

// Labels for `rig` from its description. Throws InputError naming `file` when the rig is not one of
// the presets (no labeler knows its lips and lids).
FaceLabeling label_face(const BlendshapeRig& rig, const RigDescription& desc, const std::string& file);

// The label image values (FaceLabel) as bits, for the tracer's label sets.
constexpr std::uint32_t label_bit(render::FaceLabel label) { return 1u << render::label_value(label); }

}  // namespace oris::synth
