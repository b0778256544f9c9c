// Reading, validating and writing captures (`oris.capture`) and helmet rigs (`oris.cameras`),
// spec/formats.md. Every reader throws InputError(file, JSON path, "expected ...") on bad input; the
// writers are atomic (AtomicFile). Pixels, rig units. Pure functions (safe to call concurrently).
#pragma once

#include <string>
#include <vector>

#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// Parses and validates a capture on its own: header, types, finite numbers, cameras (unique names,
// size > 0, 3x4 projection), frames strictly increasing within [first_frame, first_frame + frame_count),
// markers and curves on known cameras, curve contours among kContourNames, spans in [0, 1], >= 2 points.
Capture read_capture(const std::string& path);
Capture parse_capture(const std::string& json_text, const std::string& path_for_errors);

// The checks of parse_capture on an in-memory capture (JSON paths name where the field would be).
void validate_capture(const Capture& capture, const std::string& path_for_errors);
// Its parts, for a capture read frame by frame (capture_reader.h): the header (fps, frame_count,
// cameras; `capture.frames` is not looked at), and the element `index` of "frames" given the one before
// it (null for the first).
void validate_capture_header(const Capture& capture, const std::string& path_for_errors);
void validate_capture_frame(const Capture& capture, const CaptureFrame& frame, size_t index,
                            const CaptureFrame* previous, const std::string& path_for_errors);

// Checks the capture against the rig it will be solved on: every marker (2D and bundle) names a marker
// of `desc`, every curve a contour that `desc` has. Throws InputError naming `file` and the JSON path.
void validate_capture_against_rig(const Capture& capture, const RigDescription& desc, const std::string& file);
// The same for one frame, the element `index` of "frames".
void validate_capture_frame_against_rig(const CaptureFrame& frame, size_t index, const RigDescription& desc,
                                        const std::string& file);

// Writes the capture as JSON, atomically (validates first: an invalid capture throws InputError).
void write_capture(const Capture& capture, const std::string& path);
std::string format_capture(const Capture& capture);

// `oris.cameras`: at least one camera, names unique; optionally what one unit is in metres and the
// space the cameras are in ("helmet" for a calibrated helmet, formats.md).
struct CamerasFile {
  std::vector<Camera> cameras;
  double unit_m = 0.0;  // 0: not given (a capture's cameras are in rig units)
  std::string space;    // empty: not given
};
CamerasFile read_cameras_file(const std::string& path);
CamerasFile parse_cameras_file(const std::string& json_text, const std::string& path_for_errors);
void write_cameras_file(const CamerasFile& file, const std::string& path);
std::string format_cameras_file(const CamerasFile& file);

// The cameras alone (unit_m and space not read, not written).
std::vector<Camera> read_cameras(const std::string& path);
std::vector<Camera> parse_cameras(const std::string& json_text, const std::string& path_for_errors);
void validate_cameras(const std::vector<Camera>& cameras, const std::string& path_for_errors);
void write_cameras(const std::vector<Camera>& cameras, const std::string& path);
std::string format_cameras(const std::vector<Camera>& cameras);

}  // namespace oris::importer
