// Compiling animator overrides for one node (sdk/include/oris/runtime/compiled_overrides.h).
#include "oris/runtime/compiled_overrides.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace oris::runtime {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace

bool compile_overrides(const Overrides& overrides, const std::string& node_name,
                       const std::vector<std::string>& node_names, const std::vector<std::string>& target_names,
                       int first_frame, int last_frame, CompiledOverrides* out, std::string* error) {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!std::isfinite(overrides.corrective_amount) || overrides.corrective_amount < 0 || overrides.corrective_amount > 1)
    return fail("corrective_amount: expected a value in [0, 1], got " + std::to_string(overrides.corrective_amount));
  std::unordered_map<std::string, uint32_t> index;
  for (size_t k = 0; k < target_names.size(); ++k) index.emplace(target_names[k], uint32_t(k));
  CompiledOverrides compiled;
  compiled.corrective_amount = overrides.corrective_amount;
  compiled.target_count = target_names.size();
  for (size_t l = 0; l < overrides.layers.size(); ++l) {
    const OverrideLayer& layer = overrides.layers[l];
    const std::string at_layer = "layers[" + std::to_string(l) + "] (" + layer.name + ")";
    if (!layer.node.empty() && std::find(node_names.begin(), node_names.end(), layer.node) == node_names.end())
      return fail(at_layer + ".node: unknown node " + quoted(layer.node) + " (the clip has " + list(node_names) + ")");
    if (!layer.node.empty() && layer.node != node_name) continue;
    for (size_t i = 0; i < layer.overrides.size(); ++i) {
      const WeightOverride& o = layer.overrides[i];
      const std::string at = at_layer + ".overrides[" + std::to_string(i) + "]";
      const auto found = index.find(o.target);
      if (found == index.end()) return fail(at + ": unknown target " + quoted(o.target) + " on node " + node_name);
      if (!std::isfinite(o.value)) return fail(at + ".value: expected a finite number");
      if (!std::isfinite(o.amount)) return fail(at + ".amount: expected a finite number");
      if (o.fade[0] < 0 || o.fade[1] < 0) return fail(at + ".fade: expected frames >= 0");
      if (o.frames && (*o.frames)[0] > (*o.frames)[1]) return fail(at + ".frames: expected first <= last");
      CompiledOverride c;
      c.target = found->second;
      c.mode = o.mode;
      c.value = o.mode == OverrideMode::kMute ? 0.0 : o.value;
      c.amount = o.amount;
      c.ramped = o.frames.has_value() || o.fade[0] > 0 || o.fade[1] > 0;
      c.first_frame = o.frames ? (*o.frames)[0] : first_frame;
      c.last_frame = o.frames ? (*o.frames)[1] : last_frame;
      c.fade_in = o.fade[0];
      c.fade_out = o.fade[1];
      compiled.overrides.push_back(c);
    }
  }
  *out = std::move(compiled);
  return true;
}

bool compile_overrides(const Overrides& overrides, const Clip& clip, size_t node, CompiledOverrides* out,
                       std::string* error) {
  if (node >= clip.node_count()) {
    if (error) *error = "node " + std::to_string(node) + ": the clip has " + std::to_string(clip.node_count()) + " nodes";
    return false;
  }
  const ClipNode& n = clip.node(node);
  return compile_overrides(overrides, n.name(), clip.node_names(), n.targets().names, clip.start_frame(),
                           clip.last_frame(), out, error);
}

}  // namespace oris::runtime
