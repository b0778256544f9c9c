// Internal to the capture readers (capture_io.cpp, capture_reader.cpp), not a public header: the JSON
// parsing of an `oris.capture`'s parts (types only; the checks are capture_io.h's validate_*).
#pragma once

#include <vector>

#include "oris/importer/core/json_fields.h"
#include "oris/importer/formats/capture.h"

namespace oris::importer {

// Everything but "frames": format and version checked, fps, first_frame, frame_count, cameras.
Capture parse_capture_header(const json::JsonField& root);
// One element of "frames".
CaptureFrame parse_capture_frame(const json::JsonField& frame);
std::vector<Camera> parse_camera_list(const json::JsonField& root);

}  // namespace oris::importer
