// Which part of the face each triangle of a rig is, for the synthetic capture's label buffer
// (oris::render::FaceLabel): skin, upper and lower lip, upper and lower lid, eyeball, mouth interior,
// teeth. Curves are traced on these labels the way a roto artist traces the picture (curve_tracing.h).
// One labeler per preset (procedural, ict), each read off the preset's construction or sub-meshes.
// Deterministic, pure functions. Errors: InputError naming the rig file for any other rig. What each
// labeler calls lips and lids: docs/synth.md, "Labels".
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"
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
  render::Triangles rendered;        // the triangles to render (labels != kNotRendered), #R x 3
  render::TriangleLabels rendered_labels;  // #R
  std::map<std::string, OutlineEnds> outlines;  // per contour name (kContourNames) the rig has
};

// Labels for `rig` from its description. Throws InputError naming `file` when the rig is not one of
// the presets (no labeler knows its lips and lids).
FaceLabeling label_face(const importer::BlendshapeRig& rig, const importer::RigDescription& desc, const std::string& file);

// The label image values (FaceLabel) as bits, for the tracer's label sets.
constexpr std::uint32_t label_bit(render::FaceLabel label) { return 1u << render::label_value(label); }

}  // namespace oris::synth
