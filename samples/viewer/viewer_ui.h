// The viewer's panels (Dear ImGui): targets (filter, every target's solved and edited curve over the
// timeline with its current value, the selected target's override editor, mute, solo, mirror, reset,
// save and load), the timeline (play, pause, loop, speed, scrub with frame numbers) and the view
// (actor, creature or both, orbit, zoom, pan, wireframe, correctives). Every change goes through
// ViewerState's functions. Fixed positions and sizes from the window size: a screenshot depends on
// the state only.
#pragma once

#include <string>
#include <vector>

#include "viewer_scene.h"
#include "viewer_state.h"

namespace oris::viewer {

// The panels' rectangles for a window of width x height pixels, and what is left for the 3D view.
struct UiLayout {
  int width = 0, height = 0;
  int targets_width = 0, timeline_height = 0;
  GlRect scene;   // GL window coordinates (y up)
  GlRect qa;      // the Solver QA view's rectangle (empty when there is no capture)
};
UiLayout ui_layout(int width, int height, bool with_qa);

// Each target's weight on every frame of the clip (node 0), solved and after the overrides;
// refreshed when the state's revision changes.
class TargetCurves {
 public:
  void update(const ViewerState& state);
  const std::vector<float>& solved(size_t target) const { return solved_[target]; }
  const std::vector<float>& edited(size_t target) const { return edited_[target]; }

 private:
  unsigned revision_ = 0;
  std::vector<std::vector<float>> solved_, edited_;  // #T of frame_count
};

// Draws the panels (between ImGui::NewFrame and ImGui::Render). `qa_summary`: the Solver QA line, or
// empty. `weights`: node 0's current weights after the overrides.
// `qa_cameras`: the capture's helmet cameras (a choice in the view panel), or empty.
void draw_panels(ViewerState& state, const TargetCurves& curves, const std::vector<float>& weights,
                 const UiLayout& layout, const std::string& qa_summary, const std::vector<std::string>& qa_cameras);

// The empty viewer's panels (no clip open): an "Open clip" row in the timeline panel (the path field
// `path`, a NUL-terminated buffer of path_size bytes, and an Open button), `error` (the last open's, or
// empty) under it in red, an empty targets panel. True when Open was pressed (or Enter in the field)
// with a path given.
bool draw_empty_panels(char* path, size_t path_size, const std::string& error, const UiLayout& layout);

}  // namespace oris::viewer
