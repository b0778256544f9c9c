// Tracing lip and lid outlines on a label render, the way a roto artist traces them on the picture:
// the edge where one label meets another (the upper lip against the mouth opening, or against the lower
// lip where the lips touch; a lid against the eyeball), sub-pixel from a supersampled render.
//
//   LabelRender r = gl.render_labels(V, F, labels, crop_camera(camera, crop), 4);
//   auto samples = outline_samples(r, crop, label_bit(upper_lip), label_bit(mouth_interior) | ...);
//   parameterize_along_chain(samples, V, ends);            // s of each sample on the frame's mesh
//   std::vector<Eigen::Vector2d> curve = trace_outline(samples, 0.5, 1.0, 4.0);
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/render/offscreen_context.h"
#include "oris/synth/synth_camera.h"

namespace oris::synth {

// One point of a label edge.
struct OutlineSample {
  Eigen::Vector2d pixel;  // position in the original (uncropped, not supersampled) image, pixels
  Eigen::Vector3d point;  // the surface point on the inside label there (its depth), rig units
  double s = 0.0;         // the contour parameter (outline_samples: the point's rig x, until parameterized)
};

// A sample on every edge between two 4-neighbour pixels of `render`, one of an `inside` label and the
// other of an `outside` label (bit sets of label values: bit k = label k), at the edge's midpoint: the
// edge is within half a supersampled pixel of the true outline. `render` is a render of
// crop_camera(camera, crop); pixels are mapped back to the original image. An edge whose outside pixel
// is nearer to the camera than its inside pixel by more than `hidden_depth` (rig units along the
// optical axis) gives no sample: there the inside part's own edge is hidden behind the other part (the
// other lip or lid, teeth) and the line seen is that part's outline, not the inside part's.
std::vector<OutlineSample> outline_samples(const render::LabelRender& render, const ImageCrop& crop,
                                           std::uint32_t inside, std::uint32_t outside,
                                           double hidden_depth = std::numeric_limits<double>::infinity());

// Sets each sample's s from the nearest point of `chain` (vertex indices into `vertices`, the frame's
// mesh, rig units; from s = 0 to s = 1): s follows arc length along the chain, 0.5 at chain[middle]
// when middle >= 0. A sample whose nearest point is an end of the chain (it lies beyond the corner) is
// dropped.
void parameterize_along_chain(std::vector<OutlineSample>& samples, const importer::Vertices& vertices,
                              const std::vector<int>& chain, int middle);

// The traced curve: the samples with s in [s_from, s_to], in bins of s about `spacing_px` apart in the
// image, one sample per bin (the first bin's lowest s, the last's highest, the others the one nearest
// the previous pick), ordered by increasing s. Every
// point is one of the samples. Empty when fewer than 2 points remain or they cover less than
// `min_coverage` of [s_from, s_to] (the outline is not seen).
std::vector<Eigen::Vector2d> trace_outline(std::vector<OutlineSample> samples, double s_from, double s_to,
                                           double spacing_px, double min_coverage = 0.5);

}  // namespace oris::synth
