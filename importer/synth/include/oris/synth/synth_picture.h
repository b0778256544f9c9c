// A picture of one camera's view of a synthetic frame: the shaded render with the observed markers
// (discs) and the traced curves (polylines, one colour per contour) drawn over it. For docs and
// checking by eye.
#pragma once

#include <string>

#include "oris/importer/formats/capture.h"
#include "oris/render/image.h"
#include "oris/render/offscreen_context.h"
#include "oris/synth/synth_camera.h"
#include "oris/synth/synthesize.h"

namespace oris::synth {

// Camera `camera_index` of `scene` seeing `vertices`, with what `frame` tracked on it. `crop` (width 0:
// the whole image) cuts a part out, `scale` enlarges it (integer, >= 1).
render::RgbaImage synth_picture(const SynthScene& scene, const importer::Vertices& vertices, const importer::CaptureFrame& frame,
                                size_t camera_index, render::OffscreenContext& gl, const ImageCrop& crop = {},
                                int scale = 1, const std::string& caption = "");

}  // namespace oris::synth
