// The viewer's state (samples/viewer): the clip and its playback, the view, and the animator's
// per-target edits, with the functions the widgets and the --script commands both call. No GL, no
// ImGui: the panels (viewer_ui.h) read and change it only through these.
//
// The edits become one override layer "viewer" (node "": every node) after the layers of a loaded
// overrides file, which are kept as they were; a solo mutes every target not soloed. Frames are capture
// frame numbers (clip start_frame .. last_frame).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oris/overrides.h"
#include "oris/runtime/clip.h"

namespace oris::viewer {

// One target's edit: an override of the solved curve, and its mute and solo switches.
struct TargetEdit {
  bool active = false;                      // the override applies
  OverrideMode mode = OverrideMode::kReplace;  // replace, add or multiply (mute is `muted`)
  double value = 0.0;                       // replacement, addend or factor
  double amount = 1.0;                      // blend amount, 0..1
  bool ranged = false;                      // over [first, last] only
  int first = 0, last = 0;                  // capture frames, inclusive
  int fade_in = 0, fade_out = 0;            // frames
  bool muted = false, soloed = false;
};

enum class NodeView { kActor, kCreature, kSideBySide };

struct Playback {
  double frame = 0;       // capture frame (fractional while playing)
  bool playing = false;
  bool loop = true;
  double speed = 1.0;     // x real time, 0.05..4
};

struct ViewSettings {
  NodeView nodes = NodeView::kActor;
  double yaw_deg = 0, pitch_deg = 0;  // orbit around the node's centre; 0, 0: from the front
  double zoom = 1.0;                  // > 1: closer
  double pan_x = 0, pan_y = 0;        // fractions of the framed height
  bool wireframe = false;
  bool correctives = true;            // the exact correctives on
  std::string qa_camera;              // the Solver QA view's helmet camera; empty: the capture's first
};

class ViewerState {
 public:
  ViewerState(std::shared_ptr<const runtime::Clip> clip, std::string clip_path);

  const runtime::Clip& clip() const { return *clip_; }
  const std::shared_ptr<const runtime::Clip>& clip_ptr() const { return clip_; }
  const std::string& clip_path() const { return clip_path_; }
  // The actor's target names (every node shares them in oris clips; the edits are by name).
  const std::vector<std::string>& target_names() const { return target_names_; }
  bool has_node(const std::string& name) const { return clip_->find_node(name) >= 0; }

  // Playback. set_frame clamps to the clip; advance moves by dt seconds of wall time x speed,
  // wrapping when looping, else stopping at the last frame.
  Playback& playback() { return playback_; }
  const Playback& playback() const { return playback_; }
  void set_frame(double frame);
  void set_playing(bool playing) { playback_.playing = playing; }
  void set_loop(bool loop) { playback_.loop = loop; }
  void set_speed(double speed);
  void advance(double dt_s);
  int current_frame() const;  // the frame shown, rounded

  ViewSettings& view() { return view_; }
  const ViewSettings& view() const { return view_; }
  // Throws std::invalid_argument when the clip has no creature node.
  void set_node_view(NodeView v);
  void orbit(double dyaw_deg, double dpitch_deg);  // pitch clamped to +-85 degrees
  void zoom_by(double factor);                     // zoom clamped to 0.2..20
  void pan_by(double dx, double dy);

  // Edits. Each throws std::invalid_argument naming the target when it is not one of target_names()
  // (and the value when it is not finite). Every change bumps revision().
  const TargetEdit& edit(const std::string& target) const;
  void set_override(const std::string& target, OverrideMode mode, double value);
  void set_override_active(const std::string& target, bool active);  // keeps mode, value, range
  void set_override_amount(const std::string& target, double amount);
  void set_override_range(const std::string& target, int first, int last, int fade_in, int fade_out);
  void clear_override_range(const std::string& target);
  void set_muted(const std::string& target, bool muted);
  void set_soloed(const std::string& target, bool soloed);
  // X_L's edit copied onto X_R (runtime::mirrored_target_name); a target without a side is left as is.
  void mirror_left_to_right(const std::string& target);
  void mirror_all_left_to_right();
  void reset(const std::string& target);
  void reset_all();
  double corrective_amount() const { return corrective_amount_; }
  void set_corrective_amount(double amount);  // 0..1
  void set_correctives_enabled(bool on);

  // The filter of the targets panel: targets whose name contains `filter` (case-insensitive).
  std::string& filter() { return filter_; }
  void set_filter(const std::string& f) { filter_ = f; }
  std::vector<std::string> filtered_targets() const;
  std::string& selected() { return selected_; }
  void select(const std::string& target);

  // The overrides: the loaded file's layers, then the "viewer" layer of the edits.
  Overrides overrides() const;
  // Replaces the edits by `o` (a layer called "viewer" with node "" becomes the edits; the others are
  // kept as loaded layers). Throws InputError naming `path` when they do not apply to the clip.
  void set_overrides(const Overrides& o, const std::string& path);
  void load_overrides(const std::string& path);   // overrides_io's reader
  void save_overrides(const std::string& path) const;  // overrides_io's writer (atomic)
  std::string& overrides_path() { return overrides_path_; }

  unsigned revision() const { return revision_; }
  std::string& status() { return status_; }  // the last save/load message, for the UI

 private:
  TargetEdit& edit_for(const std::string& target);
  void changed() { ++revision_; }

  std::shared_ptr<const runtime::Clip> clip_;
  std::string clip_path_;
  std::vector<std::string> target_names_;
  Playback playback_;
  ViewSettings view_;
  std::map<std::string, TargetEdit> edits_;
  std::vector<OverrideLayer> loaded_layers_;
  double corrective_amount_ = 1.0;
  std::string filter_, selected_, overrides_path_ = "overrides.json", status_;
  unsigned revision_ = 1;
};

const char* node_view_name(NodeView v);  // "actor", "creature", "both"

}  // namespace oris::viewer
