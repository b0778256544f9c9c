// The viewer's state (samples/viewer/viewer_state.h).
#include "viewer_state.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/runtime/compiled_overrides.h"
#include "oris/runtime/mirror_overrides.h"

using namespace oris::importer;

namespace oris::viewer {

namespace {

const char* const kViewerLayer = "viewer";

void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + ": expected a finite number");
}

}  // namespace

const char* node_view_name(NodeView v) {
  switch (v) {
    case NodeView::kActor: return "actor";
    case NodeView::kCreature: return "creature";
    case NodeView::kSideBySide: return "both";
  }
  return "actor";
}

ViewerState::ViewerState(std::shared_ptr<const runtime::Clip> clip, std::string clip_path)
    : clip_(std::move(clip)), clip_path_(std::move(clip_path)) {
  if (!clip_) throw std::invalid_argument("ViewerState: no clip");
  target_names_ = clip_->node(0).targets().names;
  playback_.frame = clip_->start_frame();
  if (!target_names_.empty()) selected_ = target_names_.front();
}

void ViewerState::set_frame(double frame) {
  if (!std::isfinite(frame)) return;
  playback_.frame = std::clamp(frame, double(clip_->start_frame()), double(clip_->last_frame()));
}

void ViewerState::set_speed(double speed) {
  if (std::isfinite(speed)) playback_.speed = std::clamp(speed, 0.05, 4.0);
}

void ViewerState::advance(double dt_s) {
  if (!playback_.playing || !(dt_s > 0)) return;
  const double first = clip_->start_frame(), last = clip_->last_frame();
  double f = playback_.frame + dt_s * clip_->fps() * playback_.speed;
  if (f > last) {
    if (playback_.loop && last > first) {
      f = first + std::fmod(f - first, last - first + 1.0);
      if (f > last) f = first;
    } else {
      f = last;
      playback_.playing = false;
    }
  }
  playback_.frame = f;
}

int ViewerState::current_frame() const { return int(std::lround(playback_.frame)); }

void ViewerState::set_node_view(NodeView v) {
  if (v != NodeView::kActor && !has_node("creature"))
    throw std::invalid_argument(clip_path_ + " has no creature node (oris retarget adds one)");
  view_.nodes = v;
}

void ViewerState::orbit(double dyaw, double dpitch) {
  if (!std::isfinite(dyaw) || !std::isfinite(dpitch)) return;
  view_.yaw_deg = std::remainder(view_.yaw_deg + dyaw, 360.0);
  view_.pitch_deg = std::clamp(view_.pitch_deg + dpitch, -85.0, 85.0);
}

void ViewerState::zoom_by(double factor) {
  if (std::isfinite(factor) && factor > 0) view_.zoom = std::clamp(view_.zoom * factor, 0.2, 20.0);
}

void ViewerState::pan_by(double dx, double dy) {
  if (!std::isfinite(dx) || !std::isfinite(dy)) return;
  view_.pan_x = std::clamp(view_.pan_x + dx, -2.0, 2.0);
  view_.pan_y = std::clamp(view_.pan_y + dy, -2.0, 2.0);
}

TargetEdit& ViewerState::edit_for(const std::string& target) {
  if (std::find(target_names_.begin(), target_names_.end(), target) == target_names_.end())
    throw std::invalid_argument("unknown target '" + target + "' (not a target of " + clip_path_ + ")");
  return edits_[target];
}

const TargetEdit& ViewerState::edit(const std::string& target) const {
  static const TargetEdit none;
  const auto it = edits_.find(target);
  return it == edits_.end() ? none : it->second;
}

void ViewerState::set_override(const std::string& target, OverrideMode mode, double value) {
  require_finite(value, "override value of " + target);
  if (mode == OverrideMode::kMute) {
    set_muted(target, true);
    return;
  }
  TargetEdit& e = edit_for(target);
  e.active = true;
  e.mode = mode;
  e.value = value;
  changed();
}

void ViewerState::set_override_active(const std::string& target, bool active) {
  edit_for(target).active = active;
  changed();
}

void ViewerState::set_override_amount(const std::string& target, double amount) {
  require_finite(amount, "override amount of " + target);
  TargetEdit& e = edit_for(target);
  e.amount = std::clamp(amount, 0.0, 1.0);
  changed();
}

void ViewerState::set_override_range(const std::string& target, int first, int last, int fade_in, int fade_out) {
  TargetEdit& e = edit_for(target);
  if (first > last) std::swap(first, last);
  e.ranged = true;
  e.first = std::clamp(first, clip_->start_frame(), clip_->last_frame());
  e.last = std::clamp(last, e.first, clip_->last_frame());
  e.fade_in = std::max(0, fade_in);
  e.fade_out = std::max(0, fade_out);
  changed();
}

void ViewerState::clear_override_range(const std::string& target) {
  edit_for(target).ranged = false;
  changed();
}

void ViewerState::set_muted(const std::string& target, bool muted) {
  edit_for(target).muted = muted;
  changed();
}

void ViewerState::set_soloed(const std::string& target, bool soloed) {
  edit_for(target).soloed = soloed;
  changed();
}

void ViewerState::mirror_left_to_right(const std::string& target) {
  edit_for(target);
  const std::string& n = target;
  if (n.size() < 2 || n.compare(n.size() - 2, 2, "_L") != 0) return;
  const std::string right = runtime::mirrored_target_name(n);
  if (std::find(target_names_.begin(), target_names_.end(), right) == target_names_.end()) return;
  edits_[right] = edits_[n];
  changed();
}

void ViewerState::mirror_all_left_to_right() {
  for (const std::string& t : target_names_)
    if (edits_.count(t)) mirror_left_to_right(t);
}

void ViewerState::reset(const std::string& target) {
  edit_for(target) = TargetEdit{};
  changed();
}

void ViewerState::reset_all() {
  edits_.clear();
  loaded_layers_.clear();
  corrective_amount_ = 1.0;
  changed();
}

void ViewerState::set_corrective_amount(double amount) {
  if (!std::isfinite(amount)) return;
  corrective_amount_ = std::clamp(amount, 0.0, 1.0);
  changed();
}

void ViewerState::set_correctives_enabled(bool on) {
  view_.correctives = on;
  changed();
}

std::vector<std::string> ViewerState::filtered_targets() const {
  auto lower = [](std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string f = lower(filter_);
  std::vector<std::string> out;
  for (const std::string& t : target_names_)
    if (f.empty() || lower(t).find(f) != std::string::npos) out.push_back(t);
  return out;
}

void ViewerState::select(const std::string& target) {
  edit_for(target);
  selected_ = target;
}

Overrides ViewerState::overrides() const {
  Overrides o;
  o.corrective_amount = corrective_amount_;
  o.layers = loaded_layers_;
  OverrideLayer layer;
  layer.name = kViewerLayer;
  bool any_solo = false;
  for (const auto& [name, e] : edits_) any_solo = any_solo || e.soloed;
  for (const std::string& t : target_names_) {  // target order: the file does not depend on edit order
    const TargetEdit& e = edit(t);
    if (e.active) {
      WeightOverride w;
      w.target = t;
      w.mode = e.mode;
      w.value = e.value;
      w.amount = e.amount;
      if (e.ranged) {
        w.frames = std::array<int, 2>{e.first, e.last};
        w.fade = {e.fade_in, e.fade_out};
      }
      layer.overrides.push_back(w);
    }
    if (e.muted || (any_solo && !e.soloed)) {
      WeightOverride m;
      m.target = t;
      m.mode = OverrideMode::kMute;
      layer.overrides.push_back(m);
    }
  }
  if (!layer.overrides.empty()) o.layers.push_back(layer);
  return o;
}

void ViewerState::set_overrides(const Overrides& o, const std::string& path) {
  // Checked against every node first, so a bad file changes nothing.
  for (size_t n = 0; n < clip_->node_count(); ++n) {
    runtime::CompiledOverrides compiled;
    std::string error;
    if (!runtime::compile_overrides(o, *clip_, n, &compiled, &error))
      throw InputError(path, "", "overrides that apply to " + clip_path_ + " (" + error + ")");
  }
  std::map<std::string, TargetEdit> edits;
  std::vector<OverrideLayer> loaded;
  for (const OverrideLayer& layer : o.layers) {
    if (layer.name != kViewerLayer || !layer.node.empty()) {
      loaded.push_back(layer);
      continue;
    }
    for (const WeightOverride& w : layer.overrides) {
      TargetEdit& e = edits[w.target];
      if (w.mode == OverrideMode::kMute) {
        e.muted = true;
        continue;
      }
      e.active = true;
      e.mode = w.mode;
      e.value = w.value;
      e.amount = w.amount;
      e.ranged = w.frames.has_value();
      if (w.frames) {
        e.first = (*w.frames)[0];
        e.last = (*w.frames)[1];
        e.fade_in = w.fade[0];
        e.fade_out = w.fade[1];
      }
    }
  }
  edits_ = std::move(edits);
  loaded_layers_ = std::move(loaded);
  corrective_amount_ = o.corrective_amount;
  changed();
}

void ViewerState::load_overrides(const std::string& path) {
  set_overrides(read_overrides(path), path);
  overrides_path_ = path;
  status_ = "loaded " + path;
}

void ViewerState::save_overrides(const std::string& path) const { write_overrides(overrides(), path); }

}  // namespace oris::viewer
