// The viewer's panels (samples/viewer/viewer_ui.h).
#include "viewer_ui.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <exception>

#include "oris/runtime/gpu_morph_frame.h"

namespace oris::viewer {

namespace {

constexpr int kTargetsWidth = 400, kTimelineHeight = 118, kViewWidth = 240;
const char* const kModes[] = {"replace", "add", "multiply"};

// A target's curves in a w x h box at the cursor: solved grey, edited orange, the current frame white.
void draw_curve(const std::vector<float>& solved, const std::vector<float>& edited, int current, float w, float h) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + h), IM_COL32(24, 26, 32, 255));
  const size_t n = solved.size();
  auto point = [&](size_t i, float v) {
    const float x = n > 1 ? p.x + w * float(i) / float(n - 1) : p.x;
    const float y = p.y + h - 1 - (h - 2) * std::clamp(v, 0.0f, 1.0f);
    return ImVec2(x, y);
  };
  for (size_t i = 1; i < n; ++i) dl->AddLine(point(i - 1, solved[i - 1]), point(i, solved[i]), IM_COL32(140, 140, 150, 255));
  for (size_t i = 1; i < n && i < edited.size(); ++i)
    if (edited[i - 1] != solved[i - 1] || edited[i] != solved[i])
      dl->AddLine(point(i - 1, edited[i - 1]), point(i, edited[i]), IM_COL32(255, 160, 40, 255), 1.5f);
  if (n > 1 && current >= 0) {
    const float x = p.x + w * float(std::min<size_t>(size_t(current), n - 1)) / float(n - 1);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + h), IM_COL32(255, 255, 255, 160));
  }
  ImGui::Dummy(ImVec2(w, h));
}

// Runs an edit, showing what went wrong instead of stopping the viewer.
template <class F>
void guarded(ViewerState& state, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    state.status() = e.what();
  }
}

void targets_panel(ViewerState& state, const TargetCurves& curves, const std::vector<float>& weights,
                   const UiLayout& layout) {
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(layout.targets_width), float(layout.height - layout.timeline_height)),
                           ImGuiCond_Always);
  ImGui::Begin("Targets", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  char filter[128];
  std::snprintf(filter, sizeof filter, "%s", state.filter().c_str());
  if (ImGui::InputText("filter", filter, sizeof filter)) state.set_filter(filter);
  float amount = float(state.corrective_amount());
  bool correctives = state.view().correctives;
  if (ImGui::Checkbox("corrective", &correctives)) state.set_correctives_enabled(correctives);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderFloat("amount##corrective", &amount, 0.0f, 1.0f, "%.2f")) state.set_corrective_amount(amount);
  if (ImGui::Button("Mirror all L>R")) state.mirror_all_left_to_right();
  ImGui::SameLine();
  if (ImGui::Button("Reset all")) state.reset_all();

  char path[512];
  std::snprintf(path, sizeof path, "%s", state.overrides_path().c_str());
  ImGui::SetNextItemWidth(220);
  if (ImGui::InputText("##path", path, sizeof path)) state.overrides_path() = path;
  ImGui::SameLine();
  if (ImGui::Button("Save")) guarded(state, [&] {
      state.save_overrides(state.overrides_path());
      state.status() = "saved " + state.overrides_path();
    });
  ImGui::SameLine();
  if (ImGui::Button("Load")) guarded(state, [&] { state.load_overrides(state.overrides_path()); });
  if (!state.status().empty()) ImGui::TextWrapped("%s", state.status().c_str());
  ImGui::Separator();

  // The selected target's editor.
  const std::string sel = state.selected();
  if (!sel.empty()) {
    const TargetEdit e = state.edit(sel);
    ImGui::Text("%s", sel.c_str());
    int mode = e.mode == OverrideMode::kAdd ? 1 : e.mode == OverrideMode::kMultiply ? 2 : 0;
    bool active = e.active;
    if (ImGui::Checkbox("override", &active)) state.set_override_active(sel, active);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    const OverrideMode modes[] = {OverrideMode::kReplace, OverrideMode::kAdd, OverrideMode::kMultiply};
    if (ImGui::Combo("mode", &mode, kModes, 3)) state.set_override(sel, modes[mode], e.value);
    float value = float(e.value), blend = float(e.amount);
    if (ImGui::SliderFloat("value", &value, e.mode == OverrideMode::kAdd ? -1.0f : 0.0f,
                           e.mode == OverrideMode::kMultiply ? 2.0f : 1.0f, "%.3f"))
      state.set_override(sel, modes[mode], value);
    if (ImGui::SliderFloat("blend", &blend, 0.0f, 1.0f, "%.2f")) state.set_override_amount(sel, blend);
    bool ranged = e.ranged;
    if (ImGui::Checkbox("frames", &ranged)) {
      if (ranged)
        state.set_override_range(sel, state.clip().start_frame(), state.clip().last_frame(), 0, 0);
      else
        state.clear_override_range(sel);
    }
    if (e.ranged) {
      int range[2] = {e.first, e.last}, fades[2] = {e.fade_in, e.fade_out};
      ImGui::SameLine();
      ImGui::SetNextItemWidth(160);
      const bool r = ImGui::DragInt2("##range", range, 0.2f, state.clip().start_frame(), state.clip().last_frame());
      ImGui::SetNextItemWidth(160);
      const bool f = ImGui::DragInt2("fade in/out", fades, 0.1f, 0, state.clip().frame_count());
      if (r || f) state.set_override_range(sel, range[0], range[1], fades[0], fades[1]);
    }
    bool muted = e.muted, soloed = e.soloed;
    if (ImGui::Checkbox("mute", &muted)) state.set_muted(sel, muted);
    ImGui::SameLine();
    if (ImGui::Checkbox("solo", &soloed)) state.set_soloed(sel, soloed);
    ImGui::SameLine();
    if (ImGui::Button("Mirror L>R")) state.mirror_left_to_right(sel);
    ImGui::SameLine();
    if (ImGui::Button("Reset")) state.reset(sel);
    ImGui::Separator();
  }

  // Every target (filtered): name, flags, current value, curves.
  ImGui::BeginChild("target list", ImVec2(0, 0), false);
  const std::vector<std::string> shown = state.filtered_targets();
  const std::vector<std::string>& names = state.target_names();
  const int current = state.current_frame() - state.clip().start_frame();
  ImGuiListClipper clipper;
  clipper.Begin(int(shown.size()), 34.0f);
  while (clipper.Step())
    for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
      const std::string& t = shown[size_t(row)];
      const size_t k = size_t(std::find(names.begin(), names.end(), t) - names.begin());
      const TargetEdit& e = state.edit(t);
      ImGui::PushID(row);
      ImGui::BeginGroup();
      char label[160];
      std::snprintf(label, sizeof label, "%s%s%s%s", t.c_str(), e.active ? " [O]" : "", e.muted ? " [M]" : "",
                    e.soloed ? " [S]" : "");
      if (ImGui::Selectable(label, t == state.selected(), 0, ImVec2(150, 28))) state.select(t);
      ImGui::SameLine();
      ImGui::Text("%.3f", k < weights.size() ? weights[k] : 0.0f);
      ImGui::SameLine(210);
      draw_curve(curves.solved(k), curves.edited(k), current, 170, 28);
      ImGui::EndGroup();
      ImGui::PopID();
    }
  ImGui::EndChild();
  ImGui::End();
}

void timeline_panel(ViewerState& state, const UiLayout& layout) {
  ImGui::SetNextWindowPos(ImVec2(0, float(layout.height - layout.timeline_height)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(layout.width), float(layout.timeline_height)), ImGuiCond_Always);
  ImGui::Begin("Timeline", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  Playback& p = state.playback();
  const runtime::Clip& clip = state.clip();
  if (ImGui::Button(p.playing ? "Pause" : "Play")) state.set_playing(!p.playing);
  ImGui::SameLine();
  if (ImGui::Button("|<")) state.set_frame(clip.start_frame());
  ImGui::SameLine();
  if (ImGui::Button("<")) state.set_frame(state.current_frame() - 1);
  ImGui::SameLine();
  if (ImGui::Button(">")) state.set_frame(state.current_frame() + 1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) state.set_frame(clip.last_frame());
  ImGui::SameLine();
  bool loop = p.loop;
  if (ImGui::Checkbox("loop", &loop)) state.set_loop(loop);
  ImGui::SameLine();
  float speed = float(p.speed);
  ImGui::SetNextItemWidth(140);
  if (ImGui::SliderFloat("speed", &speed, 0.05f, 4.0f, "%.2fx")) state.set_speed(speed);
  ImGui::SameLine();
  ImGui::Text("frame %d (%d..%d, %.0f fps)  %s", state.current_frame(), clip.start_frame(), clip.last_frame(),
              clip.fps(), state.clip_path().c_str());
  int frame = state.current_frame();
  ImGui::SetNextItemWidth(float(layout.width - 20));
  if (ImGui::SliderInt("##frame", &frame, clip.start_frame(), clip.last_frame(), "frame %d")) state.set_frame(frame);
  // Frame numbers under the scrub bar.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float bar = float(layout.width - 20);
  const int frames = clip.frame_count(), step = std::max(1, frames / 12);
  for (int i = 0; i < frames; i += step) {
    const float x = origin.x + (frames > 1 ? bar * float(i) / float(frames - 1) : 0.0f);
    char number[16];
    std::snprintf(number, sizeof number, "%d", clip.start_frame() + i);
    dl->AddLine(ImVec2(x, origin.y), ImVec2(x, origin.y + 5), IM_COL32(200, 200, 200, 255));
    dl->AddText(ImVec2(x + 2, origin.y + 3), IM_COL32(200, 200, 200, 255), number);
  }
  ImGui::Dummy(ImVec2(bar, 18));
  ImGui::End();
}

void view_panel(ViewerState& state, const UiLayout& layout, const std::string& qa_summary,
                const std::vector<std::string>& qa_cameras) {
  ImGui::SetNextWindowPos(ImVec2(float(layout.width - kViewWidth), 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(kViewWidth), float(layout.height - layout.timeline_height)), ImGuiCond_Always);
  ImGui::Begin("View", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ViewSettings& v = state.view();
  int nodes = int(v.nodes);
  const bool creature = state.has_node("creature");
  if (ImGui::RadioButton("actor", nodes == 0)) state.set_node_view(NodeView::kActor);
  if (creature) {
    ImGui::SameLine();
    if (ImGui::RadioButton("creature", nodes == 1)) guarded(state, [&] { state.set_node_view(NodeView::kCreature); });
    ImGui::SameLine();
    if (ImGui::RadioButton("both", nodes == 2)) guarded(state, [&] { state.set_node_view(NodeView::kSideBySide); });
  }
  float yaw = float(v.yaw_deg), pitch = float(v.pitch_deg), zoom = float(v.zoom);
  if (ImGui::SliderFloat("orbit", &yaw, -180.0f, 180.0f, "%.0f deg")) state.orbit(yaw - v.yaw_deg, 0);
  if (ImGui::SliderFloat("tilt", &pitch, -85.0f, 85.0f, "%.0f deg")) state.orbit(0, pitch - v.pitch_deg);
  if (ImGui::SliderFloat("zoom", &zoom, 0.2f, 20.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) state.zoom_by(zoom / v.zoom);
  float pan[2] = {float(v.pan_x), float(v.pan_y)};
  if (ImGui::SliderFloat2("pan", pan, -2.0f, 2.0f, "%.2f")) state.pan_by(pan[0] - v.pan_x, pan[1] - v.pan_y);
  ImGui::Checkbox("wireframe", &v.wireframe);
  ImGui::SameLine();
  if (ImGui::Button("Front")) {
    state.orbit(-v.yaw_deg, -v.pitch_deg);
    state.zoom_by(1.0 / v.zoom);
    state.pan_by(-v.pan_x, -v.pan_y);
  }
  ImGui::TextDisabled("drag: orbit, right: pan, wheel: zoom");
  if (!qa_summary.empty()) {
    ImGui::Separator();
    ImGui::TextUnformatted("Solver QA");
    for (size_t c = 0; c < qa_cameras.size(); ++c) {
      const bool chosen = v.qa_camera == qa_cameras[c] || (v.qa_camera.empty() && c == 0);
      if (c > 0) ImGui::SameLine();
      if (ImGui::RadioButton(qa_cameras[c].c_str(), chosen)) v.qa_camera = qa_cameras[c];
    }
    ImGui::TextWrapped("%s", qa_summary.c_str());
  }
  ImGui::End();
}

}  // namespace

UiLayout ui_layout(int width, int height, bool with_qa) {
  UiLayout l;
  l.width = width;
  l.height = height;
  l.targets_width = std::min(kTargetsWidth, width / 2);
  l.timeline_height = std::min(kTimelineHeight, height / 3);
  // The view panel takes the right column: nothing covers the 3D view.
  const int w = std::max(1, width - l.targets_width - kViewWidth), h = std::max(1, height - l.timeline_height);
  if (with_qa) {
    l.scene = {l.targets_width, l.timeline_height, w / 2, h};
    l.qa = {l.targets_width + w / 2, l.timeline_height, w - w / 2, h};
  } else {
    l.scene = {l.targets_width, l.timeline_height, w, h};
  }
  return l;
}

void TargetCurves::update(const ViewerState& state) {
  if (revision_ == state.revision()) return;
  const runtime::Clip& clip = state.clip();
  const size_t targets = clip.node(0).target_count();
  const auto fill = [&](std::vector<std::vector<float>>& out, const Overrides* o) {
    runtime::GpuMorphFrame frame(state.clip_ptr(), 0);
    frame.set_correctives_enabled(false);
    std::string error;
    if (o && !frame.set_overrides(*o, &error)) frame.clear_overrides();
    out.assign(targets, std::vector<float>(size_t(clip.frame_count())));
    for (int i = 0; i < clip.frame_count(); ++i) {
      frame.evaluate((clip.start_frame() + i - clip.time_origin_frame()) / clip.fps());
      for (size_t k = 0; k < targets; ++k) out[k][size_t(i)] = frame.weights()[k];
    }
  };
  if (solved_.empty()) fill(solved_, nullptr);
  const Overrides o = state.overrides();
  fill(edited_, &o);
  revision_ = state.revision();
}

bool draw_empty_panels(char* path, size_t path_size, const std::string& error, const UiLayout& layout) {
  constexpr ImGuiWindowFlags kFixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  const float top = float(layout.height - layout.timeline_height);
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(layout.targets_width), top), ImGuiCond_Always);
  ImGui::Begin("Targets", nullptr, kFixed);
  ImGui::TextDisabled("no clip open");
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(layout.width), float(layout.timeline_height)), ImGuiCond_Always);
  ImGui::Begin("Timeline", nullptr, kFixed);
  ImGui::TextUnformatted("Open clip");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(float(std::max(100, layout.width - 180)));
  const bool entered = ImGui::InputText("##clip path", path, path_size, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  const bool open = ImGui::Button("Open") || entered;
  if (!error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", error.c_str());
  ImGui::End();
  return open && path[0] != '\0';
}

void draw_panels(ViewerState& state, const TargetCurves& curves, const std::vector<float>& weights,
                 const UiLayout& layout, const std::string& qa_summary, const std::vector<std::string>& qa_cameras) {
  targets_panel(state, curves, weights, layout);
  timeline_panel(state, layout);
  view_panel(state, layout, qa_summary, qa_cameras);
}

}  // namespace oris::viewer
