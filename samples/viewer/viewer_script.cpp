// Scripted input (samples/viewer/viewer_script.h).
#include "viewer_script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace oris::viewer {

namespace {

// Command -> (minimum, maximum) argument counts.
const std::map<std::string, std::pair<int, int>>& commands() {
  static const std::map<std::string, std::pair<int, int>> c = {
      {"scrub", {1, 1}},        {"play", {0, 0}},           {"pause", {0, 0}},       {"loop", {1, 1}},
      {"speed", {1, 1}},        {"select", {1, 1}},         {"filter", {0, 1}},      {"set-override", {3, 4}},
      {"override-range", {3, 5}}, {"mute", {1, 1}},         {"unmute", {1, 1}},      {"solo", {1, 1}},
      {"unsolo", {1, 1}},       {"mirror", {1, 1}},         {"reset", {1, 1}},       {"reset-all", {0, 0}},
      {"corrective", {1, 1}},   {"corrective-amount", {1, 1}}, {"view", {1, 1}},     {"wireframe", {1, 1}},
      {"orbit", {2, 2}},        {"zoom", {1, 1}},           {"pan", {2, 2}},         {"save", {1, 1}},
      {"load", {1, 1}},         {"wait", {1, 1}},           {"screenshot", {1, 1}},  {"quit", {0, 0}},        {"qa-camera", {1, 1}},
      {"open", {1, 1}},
  };
  return c;
}

std::string where(const ScriptCommand& c) { return "line " + std::to_string(c.line); }

double number(const ScriptCommand& c, size_t i, const std::string& path) {
  const std::string& w = c.words.at(i);
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  if (w.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(path, where(c), "a number as argument " + std::to_string(i) + " of " + c.words[0] + ", got '" + w + "'");
  return v;
}

int integer(const ScriptCommand& c, size_t i, const std::string& path) {
  const double v = number(c, i, path);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    throw InputError(path, where(c), "a whole number as argument " + std::to_string(i) + " of " + c.words[0]);
  return int(v);
}

bool on_off(const ScriptCommand& c, const std::string& path) {
  if (c.words[1] == "on") return true;
  if (c.words[1] == "off") return false;
  throw InputError(path, where(c), c.words[0] + " on|off, got '" + c.words[1] + "'");
}

OverrideMode mode_of(const ScriptCommand& c, const std::string& path) {
  const std::string& m = c.words[2];
  if (m == "replace") return OverrideMode::kReplace;
  if (m == "add") return OverrideMode::kAdd;
  if (m == "multiply") return OverrideMode::kMultiply;
  throw InputError(path, where(c), "replace, add or multiply, got '" + m + "'");
}

// Checks the arguments that need no state (numbers, words) so a bad script fails before it runs.
void check(const ScriptCommand& c, const std::string& path) {
  const std::string& w = c.words[0];
  if (w == "scrub" || w == "wait") integer(c, 1, path);
  if (w == "speed" || w == "corrective-amount" || w == "zoom") number(c, 1, path);
  if (w == "orbit" || w == "pan") number(c, 1, path), number(c, 2, path);
  if (w == "loop" || w == "corrective" || w == "wireframe") on_off(c, path);
  if (w == "set-override") {
    mode_of(c, path);
    for (size_t i = 3; i < c.words.size(); ++i) number(c, i, path);
  }
  if (w == "override-range") {
    if (c.words.size() != 4 && c.words.size() != 6)
      throw InputError(path, where(c), "override-range TARGET FIRST LAST [FADE_IN FADE_OUT]");
    for (size_t i = 2; i < c.words.size(); ++i) integer(c, i, path);
  }
  if (w == "view" && c.words[1] != "actor" && c.words[1] != "creature" && c.words[1] != "both")
    throw InputError(path, where(c), "view actor|creature|both, got '" + c.words[1] + "'");
}

}  // namespace

std::vector<ScriptCommand> read_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "a readable script file");
  std::vector<ScriptCommand> out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::istringstream words(text);
    ScriptCommand c;
    c.line = line;
    for (std::string w; words >> w;) c.words.push_back(w);
    if (c.words.empty() || c.words[0][0] == '#') continue;
    const auto it = commands().find(c.words[0]);
    if (it == commands().end()) throw InputError(path, where(c), "a viewer command, got '" + c.words[0] + "'");
    const int args = int(c.words.size()) - 1;
    if (args < it->second.first || args > it->second.second)
      throw InputError(path, where(c), c.words[0] + " with " + std::to_string(it->second.first) +
                                           (it->second.first == it->second.second ? "" : ".." + std::to_string(it->second.second)) +
                                           " arguments, got " + std::to_string(args));
    check(c, path);
    out.push_back(std::move(c));
  }
  return out;
}

ScriptEffect run_script_command(ViewerState& s, const ScriptCommand& c, const std::string& path) {
  ScriptEffect effect;
  const std::string& w = c.words[0];
  const auto& a = c.words;
  try {
    if (w == "scrub") s.set_frame(integer(c, 1, path));
    else if (w == "play") s.set_playing(true);
    else if (w == "pause") s.set_playing(false);
    else if (w == "loop") s.set_loop(on_off(c, path));
    else if (w == "speed") s.set_speed(number(c, 1, path));
    else if (w == "select") s.select(a[1]);
    else if (w == "filter") s.set_filter(a.size() > 1 ? a[1] : "");
    else if (w == "set-override") {
      s.set_override(a[1], mode_of(c, path), number(c, 3, path));
      if (a.size() > 4) s.set_override_amount(a[1], number(c, 4, path));
      s.select(a[1]);
    } else if (w == "override-range")
      s.set_override_range(a[1], integer(c, 2, path), integer(c, 3, path), a.size() > 4 ? integer(c, 4, path) : 0,
                           a.size() > 5 ? integer(c, 5, path) : 0);
    else if (w == "mute" || w == "unmute") s.set_muted(a[1], w == "mute");
    else if (w == "solo" || w == "unsolo") s.set_soloed(a[1], w == "solo");
    else if (w == "mirror") s.mirror_left_to_right(a[1]);
    else if (w == "reset") s.reset(a[1]);
    else if (w == "reset-all") s.reset_all();
    else if (w == "corrective") s.set_correctives_enabled(on_off(c, path));
    else if (w == "corrective-amount") s.set_corrective_amount(number(c, 1, path));
    else if (w == "view")
      s.set_node_view(a[1] == "actor" ? NodeView::kActor : a[1] == "creature" ? NodeView::kCreature : NodeView::kSideBySide);
    else if (w == "wireframe") s.view().wireframe = on_off(c, path);
    else if (w == "orbit") s.orbit(number(c, 1, path), number(c, 2, path));
    else if (w == "zoom") s.zoom_by(number(c, 1, path));
    else if (w == "pan") s.pan_by(number(c, 1, path), number(c, 2, path));
    else if (w == "save") s.save_overrides(a[1]), s.status() = "saved " + a[1];
    else if (w == "load") s.load_overrides(a[1]);
    else if (w == "wait") effect.wait_frames = integer(c, 1, path);
    else if (w == "screenshot") effect.screenshot = a[1];
    else if (w == "quit") effect.quit = true;
    else if (w == "qa-camera") effect.qa_camera = a[1];
  } catch (const std::invalid_argument& e) {
    throw InputError(path, where(c), std::string(e.what()));
  }
  return effect;
}

}  // namespace oris::viewer
