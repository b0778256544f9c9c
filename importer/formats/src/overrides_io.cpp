// Animator overrides (spec/formats.md).
#include "oris/importer/formats/overrides_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/weights_table.h"

namespace oris::importer {

namespace {

using json::element_path;
using json::JsonField;
using json::member_path;

constexpr const char* kFormat = "oris.overrides";
constexpr int kVersion = 1;
constexpr OverrideMode kModes[] = {OverrideMode::kReplace, OverrideMode::kAdd, OverrideMode::kMultiply,
                                   OverrideMode::kMute};

std::string layer_path(size_t l) {
  return element_path("layers", l);
}
std::string override_path(size_t l, size_t o) {
  return element_path(member_path(layer_path(l), "overrides"), o);
}

WeightOverride parse_override(const JsonField& f) {
  WeightOverride o;
  o.target = f.required("target").as_nonempty_string();
  const JsonField mode = f.required("mode");
  const std::string mode_name = mode.as_string();
  const auto* known = std::find_if(std::begin(kModes), std::end(kModes),
                                   [&](OverrideMode m) { return mode_name == override_mode_name(m); });
  if (known == std::end(kModes))
    mode.fail("expected replace, add, multiply or mute, unknown mode \"" + mode_name + "\"");
  o.mode = *known;
  if (o.mode != OverrideMode::kMute)
    o.value = f.required("value").as_double();
  else if (auto value = f.optional("value"))
    o.value = value->as_double();
  if (auto amount = f.optional("amount")) o.amount = amount->as_double();
  if (auto frames = f.optional("frames")) {
    frames->expect_array_size(2);
    o.frames = std::array<int, 2>{frames->element(0).as_int(), frames->element(1).as_int()};
  }
  if (auto fade = f.optional("fade")) {
    fade->expect_array_size(2);
    o.fade = {fade->element(0).as_int(), fade->element(1).as_int()};
  }
  return o;
}

}  // namespace

void validate_overrides(const Overrides& overrides, const std::string& file) {
  if (!std::isfinite(overrides.corrective_amount) || overrides.corrective_amount < 0.0 ||
      overrides.corrective_amount > 1.0)
    throw InputError(file, "corrective_amount",
                     "expected an amount in [0, 1], got " + message_number(overrides.corrective_amount));
  for (size_t l = 0; l < overrides.layers.size(); ++l) {
    const OverrideLayer& layer = overrides.layers[l];
    for (size_t i = 0; i < layer.overrides.size(); ++i) {
      const WeightOverride& o = layer.overrides[i];
      const std::string path = override_path(l, i);
      if (o.target.empty()) throw InputError(file, member_path(path, "target"), "expected a target name");
      for (const auto& [field, v] : {std::pair{"value", o.value}, std::pair{"amount", o.amount}})
        if (!std::isfinite(v) || std::abs(v) > kMaxWeightMagnitude)
          throw InputError(file, member_path(path, field),
                           "expected a finite number within +-" + message_number(kMaxWeightMagnitude) + ", got " +
                               message_number(v));
      if (o.frames && (*o.frames)[0] > (*o.frames)[1])
        throw InputError(file, member_path(path, "frames"),
                         "expected [first, last] with first <= last, got [" + std::to_string((*o.frames)[0]) + ", " +
                             std::to_string((*o.frames)[1]) + "]");
      for (size_t k = 0; k < 2; ++k)
        if (o.fade[k] < 0)
          throw InputError(file, element_path(member_path(path, "fade"), k),
                           "expected a fade of >= 0 frames, got " + std::to_string(o.fade[k]));
    }
  }
}

Overrides parse_overrides(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const JsonField root(doc, path_for_errors, "");
  json::check_header(root, kFormat, kVersion);
  Overrides overrides;
  if (auto f = root.optional("corrective_amount")) overrides.corrective_amount = f->as_double();
  const JsonField layers = root.required("layers");
  for (size_t l = 0; l < layers.array_size(); ++l) {
    const JsonField lf = layers.element(l);
    OverrideLayer layer;
    if (auto name = lf.optional("name")) layer.name = name->as_string();
    if (auto node = lf.optional("node")) layer.node = node->as_string();
    const JsonField list = lf.required("overrides");
    for (size_t i = 0; i < list.array_size(); ++i) layer.overrides.push_back(parse_override(list.element(i)));
    overrides.layers.push_back(std::move(layer));
  }
  validate_overrides(overrides, path_for_errors);
  return overrides;
}

Overrides read_overrides(const std::string& path) {
  return parse_overrides(read_file(path), path);
}

void validate_overrides_against(const Overrides& overrides, const std::vector<std::string>& targets,
                                const std::vector<std::string>& nodes, const std::string& file) {
  const std::set<std::string> target_set(targets.begin(), targets.end());
  std::string node_list;
  for (const std::string& n : nodes) node_list += (node_list.empty() ? "" : ", ") + n;
  for (size_t l = 0; l < overrides.layers.size(); ++l) {
    const OverrideLayer& layer = overrides.layers[l];
    if (!layer.node.empty() && std::find(nodes.begin(), nodes.end(), layer.node) == nodes.end())
      throw InputError(file, member_path(layer_path(l), "node"),
                       "expected one of the nodes (" + node_list + "), unknown node \"" + layer.node + "\"");
    for (size_t i = 0; i < layer.overrides.size(); ++i)
      if (!target_set.count(layer.overrides[i].target))
        throw InputError(file, member_path(override_path(l, i), "target"),
                         "expected one of the " + std::to_string(targets.size()) +
                             " blendshape targets, unknown target \"" + layer.overrides[i].target + "\"");
  }
}

std::string format_overrides(const Overrides& overrides) {
  validate_overrides(overrides, "(overrides being written)");
  nlohmann::ordered_json doc = json::document_header(kFormat, kVersion);
  doc["corrective_amount"] = overrides.corrective_amount;
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  for (const OverrideLayer& layer : overrides.layers) {
    nlohmann::ordered_json jl = nlohmann::ordered_json::object();
    jl["name"] = layer.name;
    if (!layer.node.empty()) jl["node"] = layer.node;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const WeightOverride& o : layer.overrides) {
      nlohmann::ordered_json jo = nlohmann::ordered_json::object();
      jo["target"] = o.target;
      jo["mode"] = override_mode_name(o.mode);
      if (o.mode != OverrideMode::kMute || o.value != 0.0) jo["value"] = o.value;
      jo["amount"] = o.amount;
      if (o.frames) jo["frames"] = *o.frames;
      jo["fade"] = o.fade;
      list.push_back(jo);
    }
    jl["overrides"] = list;
    layers.push_back(jl);
  }
  doc["layers"] = layers;
  return json::format_json(doc);
}

void write_overrides(const Overrides& overrides, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_overrides(overrides); }));
}

std::vector<std::string> overrides_outside_frames(const Overrides& overrides, int first, int last) {
  std::vector<std::string> out;
  for (size_t l = 0; l < overrides.layers.size(); ++l) {
    const auto& layer = overrides.layers[l];
    for (size_t k = 0; k < layer.overrides.size(); ++k) {
      const auto& o = layer.overrides[k];
      if (!o.frames || ((*o.frames)[1] >= first && (*o.frames)[0] <= last)) continue;
      out.push_back("layers[" + std::to_string(l) + "].overrides[" + std::to_string(k) + "] (" + o.target +
                    ", frames " + std::to_string((*o.frames)[0]) + ".." + std::to_string((*o.frames)[1]) + ")");
    }
  }
  return out;
}

}  // namespace oris::importer
