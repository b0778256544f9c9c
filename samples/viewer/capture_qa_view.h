// Solver QA view of oris-viewer (`--capture CAPTURE --rig RIG`): one helmet camera's picture of a frame,
// the solved mesh shaded through the camera's 3x4 projection with what was tracked drawn over it (tracked
// dots, solved markers as crosses joined to them by error lines, traced curves), so the eye sees at once
// where the solve misses the capture. CaptureQaFrame is plain data (no GL); CaptureQaView draws it with
// OpenGL 3.3 core calls on the caller's current context (it creates none). Units: rig units; pixels with
// the spec/formats.md convention (origin at the image's top-left corner, y down, pixel (i, j) centred at
// (i + 0.5, j + 0.5)). Threads: the view on the thread with its context current. Errors:
// std::invalid_argument naming the camera or marker, std::runtime_error for GL errors.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::viewer {

// One marker of the rig description as this camera and frame see it.
struct QaMarker {
  std::string name;
  bool tracked = false;                                // the capture has a 2D dot for it in this camera and frame
  Eigen::Vector2d tracked_px = Eigen::Vector2d::Zero();  // pixels (tracked only)
  bool solved_in_front = false;                        // the solved skin point is in front of the camera
  Eigen::Vector2d solved_px = Eigen::Vector2d::Zero();   // pixels (solved_in_front only)
  double error_px = 0.0;                               // |solved_px - tracked_px|, pixels (compared() only)
  bool compared() const { return tracked && solved_in_front; }
};

// One traced curve of this camera and frame.
struct QaCurve {
  std::string contour;                   // one of kContourNames
  std::array<double, 2> span{0.0, 1.0};  // the part of the contour it covers
  std::vector<Eigen::Vector2d> points;   // pixels, at least 2
};

// A frame of the capture seen through one camera, with the solved mesh's markers for comparison.
struct CaptureQaFrame {
  int frame = 0;           // capture frame number
  bool in_capture = false; // the capture has tracking data for this frame (else no tracked markers or curves)
  importer::Camera camera;           // the capture camera (name, width x height pixels, 3x4 projection)
  // Every marker of the rig description in description order (tracked or not), then any tracked
  // marker the description does not know (tracked only, never compared).
  std::vector<QaMarker> markers;
  std::vector<QaCurve> curves;
};

// The frame's overlays for camera `camera_name` and the solved mesh `positions` (#V x 3 floats, x y z,
// rig units). Throws std::invalid_argument naming the camera when the capture has none of that name,
// or naming the marker when a marker's triangle indexes outside the #V vertices. A frame number the
// capture has no tracking for gives in_capture = false and solved markers only.
CaptureQaFrame make_capture_qa_frame(const importer::Capture& capture, const importer::RigDescription& desc, int frame,
                                     const std::string& camera_name, const float* positions, int vertex_count);

// Reprojection error of the frame's compared markers (tracked and solved in front), pixels.
struct ReprojectionSummary {
  int tracked = 0;           // tracked markers in this camera and frame
  int compared = 0;          // of which the solve has in front of the camera
  double mean_px = 0.0;      // mean error over the compared markers (0 when none)
  double rms_px = 0.0;
  double max_px = 0.0;
  std::string worst_marker;  // the marker with max_px (empty when none)
  int curves = 0;            // traced curves in this camera and frame
};
ReprojectionSummary summarize(const CaptureQaFrame& frame);

// One line for the viewer's panel, e.g. "frame 315, hmc_left: 81/81 markers, mean 0.23 px, max 0.61 px
// (m098), 4 curves"; "frame 7, hmc_left: no tracking" outside the capture.
std::string summary_text(const CaptureQaFrame& frame, const ReprojectionSummary& summary);
inline std::string summary_text(const CaptureQaFrame& frame) { return summary_text(frame, summarize(frame)); }

// Colours are straight RGBA in [0, 1]; sizes in viewport (screen) pixels at the camera's own size or
// larger (see overlay_min_scale for smaller pictures). Overlays are drawn in this order, each over the last: curves, error
// lines, solved crosses, tracked dots.
struct CaptureQaStyle {
  std::array<float, 4> background{0.10f, 0.11f, 0.13f, 1.0f};
  std::array<float, 3> mesh_color{0.78f, 0.66f, 0.60f};
  float ambient = 0.25f, headlight = 0.75f;  // flat shading, light at the camera
  bool draw_mesh = true;
  bool draw_mesh_over_footage = false;  // with a QaBackdrop: the footage instead of the mesh (the paper's Figure 4a)

  std::array<float, 4> tracked_color{0.10f, 0.90f, 0.20f, 1.0f};  // green dots
  std::array<float, 4> solved_color{1.00f, 0.15f, 0.85f, 1.0f};   // magenta crosses
  std::array<float, 4> error_line_color{1.00f, 0.90f, 0.10f, 1.0f};  // yellow tracked -> solved lines
  std::array<float, 4> curve_color{0.10f, 0.75f, 1.00f, 1.0f};    // cyan polylines
  float tracked_radius_px = 2.5f;
  float solved_cross_half_px = 6.0f;  // half the arm length of a cross: longer than the dot, so it shows around it
  float solved_cross_width_px = 1.5f;
  float error_line_width_px = 1.0f;
  float curve_width_px = 1.5f;
  bool draw_untracked_solved = false;  // also crosses for markers this camera did not track
  // Where the picture is drawn smaller than the camera's size, the overlays shrink with it, down to
  // this fraction of the sizes above (1: never shrink), so a small panel is not all dots.
  float overlay_min_scale = 0.5f;
};

// The camera's footage frame behind the overlays: 8-bit RGB, rows top first, the camera's width x height,
// already undistorted into the camera's ideal pinhole (footage_backdrop.h), so the overlays' pixels land on it.
struct QaBackdrop {
  int width = 0, height = 0;
  const std::uint8_t* rgb = nullptr;  // width x height x 3 bytes, tightly packed
};

// Where in the viewport the camera's picture lands: the camera image fitted inside it, aspect kept,
// centred (GL window coordinates, y up, pixels).
struct QaViewport {
  int x = 0, y = 0, width = 0, height = 0;
};
QaViewport fit_camera_image(const importer::Camera& camera, const QaViewport& viewport);

// Draws with OpenGL 3.3 core calls on the context current when constructed (and at every draw).
// Owns its shaders, buffers and vertex arrays; delete it while that context is still current.
//
//   oris::importer::LoadedRig rig = oris::importer::load_rig(rig_path);
//   oris::importer::Capture capture = oris::importer::read_capture(capture_path);
//   oris::importer::validate_capture_against_rig(capture, rig.description, capture_path);
//   oris::viewer::CaptureQaView qa;  // GL context current
//   ...per drawn frame, `solved` the frame's #V x 3 positions in rig units (a PC2 sample / unit_m):
//   auto f = oris::viewer::make_capture_qa_frame(capture, rig.description, frame, camera, solved, nv);
//   qa.draw(solved, nv, triangles, nf, f, {0, 0, window_width, window_height});
//   ImGui::TextUnformatted(oris::viewer::summary_text(f).c_str());  // or summarize(f) for the numbers
class CaptureQaView {
 public:
  // Compiles the shaders. Throws std::runtime_error with the compiler's log when they do not compile.
  CaptureQaView();
  ~CaptureQaView();
  CaptureQaView(const CaptureQaView&) = delete;
  CaptureQaView& operator=(const CaptureQaView&) = delete;

  // Into the framebuffer bound now: clears fit_camera_image(frame.camera, viewport) to the background,
  // draws the mesh (`positions`: #V x 3 floats, rig units; `triangles`: #F x 3 vertex indices) shaded
  // through frame.camera's projection (upright on screen: GL window y = image height - v), then the
  // overlays of `frame`, in that rectangle only (scissored). Near and far planes bracket the mesh.
  // The GL state it changes (viewport, scissor, depth test, blending, program, bindings) is restored to
  // GL defaults (depth test and scissor off, blending off, program and vertex array 0) on return, the
  // viewport to `viewport`. With `backdrop`, the footage fills the picture first and the mesh is drawn only with
  // style.draw_mesh_over_footage. Throws std::invalid_argument for a triangle outside the vertices or a backdrop
  // of another size than the camera's, and std::runtime_error for a GL error.
  void draw(const float* positions, int vertex_count, const std::uint32_t* triangles, int triangle_count,
            const CaptureQaFrame& frame, const QaViewport& viewport, const CaptureQaStyle& style = {},
            const QaBackdrop* backdrop = nullptr);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::viewer
