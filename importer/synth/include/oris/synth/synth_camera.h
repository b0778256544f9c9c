// The capture's cameras as the renderer sees them, and image crops of them (the tracer renders only
// the mouth and the eyes at high resolution).
#pragma once

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/render/camera.h"

namespace oris::synth {

// `camera` with near and far depths that bracket `vertices` (rig units): near half the nearest
// vertex's depth in front of the camera, far twice the farthest's.
render::PinholeCamera pinhole_of(const importer::Camera& camera, const importer::Vertices& vertices);

// A rectangle of an image, pixels: [x0, x0 + width) x [y0, y0 + height).
struct ImageCrop {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// The camera that sees only `crop` of `camera`'s image: its pixel (i, j) is pixel (x0 + i, y0 + j) of
// the original.
render::PinholeCamera crop_camera(const render::PinholeCamera& camera, const ImageCrop& crop);

// The bounding box of the projections of `points` (#N x 3, rig units; rows `rows`) grown by `margin_px`
// and clipped to the image; width 0 when nothing is in front of the camera or inside the image.
ImageCrop crop_around(const render::PinholeCamera& camera, const importer::Vertices& points, const std::vector<int>& rows,
                      double margin_px);

}  // namespace oris::synth
