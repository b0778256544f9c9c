// Internal to the capture readers (capture_io.cpp, capture_reader.cpp) and the registration reader, not
// a public header: the JSON parsing of an `oris.capture`'s parts (types only; the checks are
// capture_io.h's validate_*), and the 3x4 matrices and rigid poses that cameras and registrations share.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/core/json_fields.h"
#include "oris/importer/formats/capture.h"

namespace oris::importer {

// Everything but "frames": format and version checked, fps, first_frame, frame_count, cameras.
Capture parse_capture_header(const json::JsonField& root);
// One element of "frames".
CaptureFrame parse_capture_frame(const json::JsonField& frame);
std::vector<Camera> parse_camera_list(const json::JsonField& root);

// A 3x4 matrix as three rows of four numbers, read and written.
Projection parse_matrix34(const json::JsonField& f);
nlohmann::ordered_json matrix34_json(const Projection& m);
// Throws InputError(file, path, ...) unless `pose` is finite and its left 3x3 a rotation (R R^T = I to
// 1e-6, det R = +1).
void check_rigid_pose(const Pose& pose, const std::string& file, const std::string& path);

}  // namespace oris::importer
