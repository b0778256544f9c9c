// oris-viewer's program logic (samples/viewer), shared by the window build (main_window.cpp: GLFW and
// libGL) and the headless build (main_headless.cpp: OSMesa, for --screenshot): the command line, the
// clip and files it loads, --bake, the scripted input, and one frame of the UI and the 3D view on
// whichever GL context is current. No GL library and no window system is linked here.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer_script.h"
#include "viewer_state.h"

namespace oris::viewer {

struct ViewerOptions {
  std::string clip, overrides, capture, rig, screenshot, bake, script;
  std::vector<std::string> footage;  // NAME=PATH per helmet camera (the Solver QA view's backdrop; needs capture)
  std::optional<long> frame;
  int width = 1280, height = 720;  // window or screenshot size, pixels
};

// `oris-viewer [CLIP.glb] [--overrides O.json] [--capture C.capture.json --rig R.rig.json [--footage NAME=PATTERN ...]]
// [--screenshot OUT.png --frame N] [--bake OUT.glb] [--width W --height H] [--script FILE]`.
// nullopt when --help was asked for (printed on stdout). Throws cli::UsageError (exit 2), also for
// --screenshot, --bake, --overrides, --capture or --frame without CLIP.glb (refused, not kept for later).
std::optional<ViewerOptions> parse_viewer_options(int argc, char** argv);

class ViewerApp {
 public:
  // Loads the clip, the overrides, the capture and rig, the script. Throws InputError naming the file
  // (exit 1) or cli::UsageError (--frame outside the clip: exit 2). Without options.clip: the empty
  // viewer (no state until open_clip).
  explicit ViewerApp(const ViewerOptions& options);
  ~ViewerApp();

  const ViewerOptions& options() const { return options_; }
  bool has_clip() const { return state_ != nullptr; }
  ViewerState& state() { return *state_; }  // has_clip() only

  // The "Open clip" button and the script's `open PATH`: loads `path` (oris::loader::load_clip) in place
  // of the open clip, with fresh edits, playback and view (the overrides reset). A file that does not
  // load leaves the viewer as it was, with the error naming the file in the UI (and on stderr):
  // returns false.
  bool open_clip(const std::string& path);
  const std::string& open_error() const { return open_error_; }

  // --bake OUT.glb: the clip with the overrides written into it (clip_overrides_bake.h).
  void bake() const;

  // Creates the ImGui context (fixed font and style, no .ini file). Before the platform backend.
  void create_ui();
  // After a GL 3.3 context is current: the ImGui OpenGL3 renderer, the scene's GPU buffers, the QA view.
  void init_gl();
  // The same context current: frees what init_gl made.
  void shutdown_gl();
  // After the platform backend's shutdown: the ImGui context.
  void destroy_ui();

  // One frame into the bound framebuffer of width x height pixels, after the platform's NewFrame:
  // the mouse (orbit, pan, zoom over the 3D view), playback by dt_s seconds, the panels, the 3D view
  // and the Solver QA view, then ImGui's draw.
  void frame(int width, int height, double dt_s);

  // The script: runs the next command unless a `wait` is pending. Returns its effect (quit, a
  // screenshot to take); done() once every command has run.
  ScriptEffect step_script();
  bool script_done() const { return next_command_ >= script_.size() && wait_ == 0; }

 private:
  struct Gl;
  struct Qa;
  ViewerOptions options_;
  std::unique_ptr<ViewerState> state_;  // null: no clip open
  std::array<char, 1024> open_path_{};  // the "Open clip" path field
  std::string open_error_;              // the last open's error, for the UI
  std::vector<ScriptCommand> script_;
  size_t next_command_ = 0;
  int wait_ = 0;
  std::unique_ptr<Qa> qa_;
  std::unique_ptr<Gl> gl_;
};

// The bound framebuffer's width x height pixels, top row first (GL's rows flipped), as a PNG written
// atomically.
void write_framebuffer_png(int width, int height, const std::string& path);

}  // namespace oris::viewer
