// The C API (sdk/include/oris/oris.h) over the C++ runtime: handles own a shared clip or a Player, every
// entry point catches everything (std::bad_alloc -> ORIS_ERROR_OUT_OF_MEMORY, anything else ->
// ORIS_ERROR_INTERNAL) and keeps its message in a thread-local string for oris_last_error().
#include "oris/oris.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <utility>

#include "oris/loader/load_clip.h"
#include "oris/overrides.h"
#include "oris/runtime/clip.h"
#include "oris/runtime/player.h"
#include "oris/version.h"

struct oris_clip {
  std::shared_ptr<const oris::runtime::Clip> clip;
};

struct oris_player {
  std::unique_ptr<oris::runtime::Player> player;
  oris::Overrides overrides;  // one layer ("c_api", every node) holding the added weight overrides
};

namespace {

thread_local std::string last_error;

// A C enum's value as its underlying integer, read without loading the enum: C lets a caller store
// any int in it, and a C++ load of a value outside the enumerators' range is undefined.
template <class Enum>
std::underlying_type_t<Enum> enum_bits(const Enum& value) {
  std::underlying_type_t<Enum> bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

oris_status succeed() {
  last_error.clear();
  return ORIS_OK;
}

oris_status fail(oris_status status, const std::string& message) {
  try {
    last_error = message;
  } catch (...) {
    last_error.clear();  // out of memory for the message itself: the status still says what happened
  }
  return status;
}

// Runs `body` (returning an oris_status) with no exception escaping.
template <class Body>
oris_status guarded(const char* function, Body&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(ORIS_ERROR_OUT_OF_MEMORY, std::string(function) + ": out of memory");
  } catch (const std::exception& e) {
    return fail(ORIS_ERROR_INTERNAL, std::string(function) + ": " + e.what());
  } catch (...) {
    return fail(ORIS_ERROR_INTERNAL, std::string(function) + ": unknown exception");
  }
}

oris_status null_argument(const char* function, const char* argument) {
  return fail(ORIS_ERROR_INVALID_ARGUMENT, std::string(function) + ": " + argument + " is NULL");
}

// Loads through `load` (a callable returning the clip), mapping the loader's errors to BAD_FILE.
template <class Load>
oris_status load_into(const char* function, Load&& load, oris_clip** out_clip) {
  std::shared_ptr<const oris::runtime::Clip> clip;
  try {
    clip = load();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return fail(ORIS_ERROR_BAD_FILE, e.what());
  }
  if (!clip) return fail(ORIS_ERROR_BAD_FILE, std::string(function) + ": the loader returned no clip");
  auto handle = std::make_unique<oris_clip>();
  handle->clip = std::move(clip);
  *out_clip = handle.release();
  return succeed();
}

oris_status check_node(const char* function, const oris_clip* clip, uint32_t node) {
  if (clip == nullptr || !clip->clip) return null_argument(function, "clip");
  if (node >= clip->clip->node_count())
    return fail(ORIS_ERROR_NOT_FOUND, std::string(function) + ": node " + std::to_string(node) + " out of range (" +
                                          std::to_string(clip->clip->node_count()) + " nodes)");
  return ORIS_OK;
}

oris_status copy_name(const char* function, const std::string& name, char* buffer, size_t capacity,
                      size_t* out_length) {
  if (buffer == nullptr && capacity != 0) return null_argument(function, "buffer (with a nonzero capacity)");
  if (out_length != nullptr) *out_length = name.size();
  if (capacity < name.size() + 1) {
    if (buffer == nullptr && out_length != nullptr) return succeed();  // a size query
    return fail(ORIS_ERROR_BUFFER_TOO_SMALL, std::string(function) + ": the name needs " +
                                                 std::to_string(name.size() + 1) + " bytes, capacity " +
                                                 std::to_string(capacity));
  }
  std::memcpy(buffer, name.c_str(), name.size() + 1);
  return succeed();
}

// A #V x 3 float vertex buffer as a strided span, after the conventions' checks.
oris_status vertex_buffer(const char* function, const char* what, float* data, size_t byte_stride,
                          size_t capacity_bytes, size_t vertex_count, oris::runtime::StridedSpan<float>* out) {
  const size_t stride = byte_stride == 0 ? 3 * sizeof(float) : byte_stride;
  const std::string prefix = std::string(function) + ": " + what;
  if (data == nullptr) return null_argument(function, what);
  oris::runtime::StridedSpan<float> span(data, vertex_count, stride);
  if (!span.valid_for(3))
    return fail(ORIS_ERROR_INVALID_ARGUMENT,
                prefix + ": expected a float-aligned buffer and a byte stride that is a multiple of 4, at least 12 (got " +
                    std::to_string(byte_stride) + ")");
  const size_t needed = vertex_count == 0 ? 0 : (vertex_count - 1) * stride + 3 * sizeof(float);
  if (vertex_count != 0 && (vertex_count - 1) > (SIZE_MAX - 3 * sizeof(float)) / stride)
    return fail(ORIS_ERROR_INVALID_ARGUMENT, prefix + ": byte stride too large");
  if (capacity_bytes < needed)
    return fail(ORIS_ERROR_BUFFER_TOO_SMALL, prefix + ": " + std::to_string(vertex_count) + " vertices at stride " +
                                                 std::to_string(stride) + " need " + std::to_string(needed) +
                                                 " bytes, capacity " + std::to_string(capacity_bytes));
  *out = span;
  return ORIS_OK;
}

bool spans_overlap(const oris::runtime::StridedSpan<float>& a, const oris::runtime::StridedSpan<float>& b) {
  if (a.empty() || b.empty()) return false;
  const auto begin = [](const auto& s) { return reinterpret_cast<uintptr_t>(s.data()); };
  const auto end = [](const auto& s) { return reinterpret_cast<uintptr_t>(s[s.size() - 1] + 3); };
  if (end(a) <= begin(b) || end(b) <= begin(a)) return false;
  // Interleaved in one vertex buffer (same stride, distinct 12-byte slots) is fine.
  if (a.byte_stride() != b.byte_stride()) return true;
  const uintptr_t offset = (begin(a) > begin(b) ? begin(a) - begin(b) : begin(b) - begin(a)) % a.byte_stride();
  return offset < 12 || a.byte_stride() - offset < 12;
}

// Recompiles the player's structured overrides; on failure restores `previous`.
oris_status apply_overrides(const char* function, oris_player* player, oris::Overrides previous) {
  std::string error;
  if (player->player->set_overrides(player->overrides, &error)) return succeed();
  player->overrides = std::move(previous);
  const bool unknown = error.find("unknown target") != std::string::npos;
  return fail(unknown ? ORIS_ERROR_NOT_FOUND : ORIS_ERROR_INVALID_ARGUMENT, std::string(function) + ": " + error);
}

}  // namespace

extern "C" {

const char* oris_version(void) { return oris::version(); }

const char* oris_status_name(oris_status status) {
  switch (enum_bits(status)) {
    case ORIS_OK: return "ORIS_OK";
    case ORIS_ERROR_INVALID_ARGUMENT: return "ORIS_ERROR_INVALID_ARGUMENT";
    case ORIS_ERROR_IO: return "ORIS_ERROR_IO";
    case ORIS_ERROR_BAD_FILE: return "ORIS_ERROR_BAD_FILE";
    case ORIS_ERROR_NOT_FOUND: return "ORIS_ERROR_NOT_FOUND";
    case ORIS_ERROR_BUFFER_TOO_SMALL: return "ORIS_ERROR_BUFFER_TOO_SMALL";
    case ORIS_ERROR_OUT_OF_MEMORY: return "ORIS_ERROR_OUT_OF_MEMORY";
    case ORIS_ERROR_INTERNAL: return "ORIS_ERROR_INTERNAL";
  }
  return "unknown";
}

const char* oris_last_error(void) { return last_error.c_str(); }

oris_status oris_clip_load_file(const char* path, oris_clip** out_clip) {
  constexpr const char* kFn = "oris_clip_load_file";
  return guarded(kFn, [&] {
    if (out_clip == nullptr) return null_argument(kFn, "out_clip");
    if (path == nullptr) return null_argument(kFn, "path");
    {
      std::ifstream probe(path, std::ios::binary);
      if (!probe) return fail(ORIS_ERROR_IO, std::string(path) + ": cannot open the file for reading");
    }
    return load_into(kFn, [&] { return oris::loader::load_clip(path); }, out_clip);
  });
}

oris_status oris_clip_load_memory(const void* bytes, size_t size, oris_clip** out_clip) {
  constexpr const char* kFn = "oris_clip_load_memory";
  return guarded(kFn, [&] {
    if (out_clip == nullptr) return null_argument(kFn, "out_clip");
    if (bytes == nullptr && size != 0) return null_argument(kFn, "bytes");
    const std::string copy(static_cast<const char*>(bytes), size);
    return load_into(kFn, [&] { return oris::loader::load_clip_from_memory(copy, "<memory>"); }, out_clip);
  });
}

void oris_clip_destroy(oris_clip* clip) { delete clip; }

oris_status oris_clip_get_info(const oris_clip* clip, oris_clip_info* out_info) {
  constexpr const char* kFn = "oris_clip_get_info";
  return guarded(kFn, [&] {
    if (clip == nullptr || !clip->clip) return null_argument(kFn, "clip");
    if (out_info == nullptr) return null_argument(kFn, "out_info");
    const oris::runtime::Clip& c = *clip->clip;
    oris_clip_info info{};
    info.fps = c.fps();
    info.time_origin_frame = c.time_origin_frame();
    info.start_frame = c.start_frame();
    info.last_frame = c.last_frame();
    info.frame_count = c.frame_count();
    info.start_time_s = c.start_time();
    info.end_time_s = c.end_time();
    info.node_count = static_cast<uint32_t>(c.node_count());
    *out_info = info;
    return succeed();
  });
}

oris_status oris_clip_get_node_info(const oris_clip* clip, uint32_t node, oris_node_info* out_info) {
  constexpr const char* kFn = "oris_clip_get_node_info";
  return guarded(kFn, [&] {
    if (const oris_status s = check_node(kFn, clip, node); s != ORIS_OK) return s;
    if (out_info == nullptr) return null_argument(kFn, "out_info");
    const oris::runtime::ClipNode& n = clip->clip->node(node);
    oris_node_info info{};
    info.vertex_count = static_cast<uint32_t>(n.vertex_count());
    info.triangle_count = static_cast<uint32_t>(n.triangle_count());
    info.target_count = static_cast<uint32_t>(n.target_count());
    info.corrective_vertex_count = static_cast<uint32_t>(n.corrective_vertex_count());
    *out_info = info;
    return succeed();
  });
}

oris_status oris_clip_find_node(const oris_clip* clip, const char* name, uint32_t* out_node) {
  constexpr const char* kFn = "oris_clip_find_node";
  return guarded(kFn, [&] {
    if (clip == nullptr || !clip->clip) return null_argument(kFn, "clip");
    if (name == nullptr) return null_argument(kFn, "name");
    if (out_node == nullptr) return null_argument(kFn, "out_node");
    const int index = clip->clip->find_node(name);
    if (index < 0) return fail(ORIS_ERROR_NOT_FOUND, std::string(kFn) + ": no node \"" + name + "\" in the clip");
    *out_node = static_cast<uint32_t>(index);
    return succeed();
  });
}

oris_status oris_clip_get_node_name(const oris_clip* clip, uint32_t node, char* buffer, size_t capacity,
                                    size_t* out_length) {
  constexpr const char* kFn = "oris_clip_get_node_name";
  return guarded(kFn, [&] {
    if (const oris_status s = check_node(kFn, clip, node); s != ORIS_OK) return s;
    return copy_name(kFn, clip->clip->node(node).name(), buffer, capacity, out_length);
  });
}

oris_status oris_clip_get_target_name(const oris_clip* clip, uint32_t node, uint32_t target, char* buffer,
                                      size_t capacity, size_t* out_length) {
  constexpr const char* kFn = "oris_clip_get_target_name";
  return guarded(kFn, [&] {
    if (const oris_status s = check_node(kFn, clip, node); s != ORIS_OK) return s;
    const oris::runtime::ClipNode& n = clip->clip->node(node);
    if (target >= n.target_count())
      return fail(ORIS_ERROR_NOT_FOUND, std::string(kFn) + ": target " + std::to_string(target) + " out of range (" +
                                            std::to_string(n.target_count()) + " targets)");
    return copy_name(kFn, n.targets().names[target], buffer, capacity, out_length);
  });
}

oris_status oris_clip_copy_triangles(const oris_clip* clip, uint32_t node, uint32_t* out_indices, size_t capacity) {
  constexpr const char* kFn = "oris_clip_copy_triangles";
  return guarded(kFn, [&] {
    if (const oris_status s = check_node(kFn, clip, node); s != ORIS_OK) return s;
    if (out_indices == nullptr) return null_argument(kFn, "out_indices");
    const std::vector<uint32_t>& triangles = clip->clip->node(node).triangles();
    if (capacity < triangles.size())
      return fail(ORIS_ERROR_BUFFER_TOO_SMALL, std::string(kFn) + ": " + std::to_string(triangles.size()) +
                                                   " indices needed, capacity " + std::to_string(capacity));
    std::memcpy(out_indices, triangles.data(), triangles.size() * sizeof(uint32_t));
    return succeed();
  });
}

oris_status oris_clip_copy_neutral_positions(const oris_clip* clip, uint32_t node, float* positions,
                                             size_t byte_stride, size_t capacity_bytes) {
  constexpr const char* kFn = "oris_clip_copy_neutral_positions";
  return guarded(kFn, [&] {
    if (const oris_status s = check_node(kFn, clip, node); s != ORIS_OK) return s;
    const oris::runtime::ClipNode& n = clip->clip->node(node);
    oris::runtime::StridedSpan<float> out;
    if (const oris_status s = vertex_buffer(kFn, "positions", positions, byte_stride, capacity_bytes,
                                            n.vertex_count(), &out);
        s != ORIS_OK)
      return s;
    for (size_t v = 0; v < n.vertex_count(); ++v) std::memcpy(out[v], &n.positions()[3 * v], 3 * sizeof(float));
    return succeed();
  });
}

oris_status oris_player_create(const oris_clip* clip, const char* node_name, oris_player** out_player) {
  constexpr const char* kFn = "oris_player_create";
  return guarded(kFn, [&] {
    if (clip == nullptr || !clip->clip) return null_argument(kFn, "clip");
    if (node_name == nullptr) return null_argument(kFn, "node_name");
    if (out_player == nullptr) return null_argument(kFn, "out_player");
    const int node = clip->clip->find_node(node_name);
    if (node < 0) return fail(ORIS_ERROR_NOT_FOUND, std::string(kFn) + ": no node \"" + node_name + "\" in the clip");
    auto handle = std::make_unique<oris_player>();
    handle->player = std::make_unique<oris::runtime::Player>(clip->clip, static_cast<size_t>(node));
    handle->overrides.layers.push_back(oris::OverrideLayer{"c_api", "", {}});
    *out_player = handle.release();
    return succeed();
  });
}

void oris_player_destroy(oris_player* player) { delete player; }

oris_status oris_player_evaluate(oris_player* player, double time_s, float* positions, size_t positions_byte_stride,
                                 size_t positions_capacity_bytes, float* normals, size_t normals_byte_stride,
                                 size_t normals_capacity_bytes) {
  constexpr const char* kFn = "oris_player_evaluate";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    if (!std::isfinite(time_s)) return fail(ORIS_ERROR_INVALID_ARGUMENT, std::string(kFn) + ": time_s is not finite");
    const size_t vertices = player->player->vertex_count();
    oris::runtime::StridedSpan<float> p, n;
    if (const oris_status s = vertex_buffer(kFn, "positions", positions, positions_byte_stride,
                                            positions_capacity_bytes, vertices, &p);
        s != ORIS_OK)
      return s;
    if (normals != nullptr) {
      if (const oris_status s =
              vertex_buffer(kFn, "normals", normals, normals_byte_stride, normals_capacity_bytes, vertices, &n);
          s != ORIS_OK)
        return s;
      if (spans_overlap(p, n))
        return fail(ORIS_ERROR_INVALID_ARGUMENT, std::string(kFn) + ": the normals overlap the positions");
    }
    if (!player->player->evaluate(time_s, p, n))
      return fail(ORIS_ERROR_INVALID_ARGUMENT, std::string(kFn) + ": the player refused the buffers");
    return succeed();
  });
}

oris_status oris_player_copy_weights(const oris_player* player, float* out_weights, size_t capacity) {
  constexpr const char* kFn = "oris_player_copy_weights";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    if (out_weights == nullptr) return null_argument(kFn, "out_weights");
    const auto weights = player->player->weights();
    if (capacity < weights.size())
      return fail(ORIS_ERROR_BUFFER_TOO_SMALL, std::string(kFn) + ": " + std::to_string(weights.size()) +
                                                   " weights needed, capacity " + std::to_string(capacity));
    if (!weights.empty()) std::memcpy(out_weights, weights.data(), weights.size() * sizeof(float));
    return succeed();
  });
}

oris_status oris_player_set_correctives_enabled(oris_player* player, int enabled) {
  constexpr const char* kFn = "oris_player_set_correctives_enabled";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    player->player->set_correctives_enabled(enabled != 0);
    return succeed();
  });
}

oris_status oris_player_set_corrective_amount(oris_player* player, double amount) {
  constexpr const char* kFn = "oris_player_set_corrective_amount";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    if (!(amount >= 0.0 && amount <= 1.0))
      return fail(ORIS_ERROR_INVALID_ARGUMENT, std::string(kFn) + ": amount must be in [0, 1]");
    oris::Overrides previous = player->overrides;
    player->overrides.corrective_amount = amount;
    return apply_overrides(kFn, player, std::move(previous));
  });
}

oris_weight_override oris_weight_override_default(const char* target) {
  oris_weight_override o;
  std::memset(&o, 0, sizeof o);
  o.target = target;
  o.mode = ORIS_OVERRIDE_REPLACE;
  o.amount = 1.0;
  return o;
}

oris_status oris_player_add_weight_override(oris_player* player, const oris_weight_override* override_) {
  constexpr const char* kFn = "oris_player_add_weight_override";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    if (override_ == nullptr) return null_argument(kFn, "override_");
    if (override_->target == nullptr) return null_argument(kFn, "override_->target");
    oris::WeightOverride o;
    o.target = override_->target;
    switch (enum_bits(override_->mode)) {
      case ORIS_OVERRIDE_REPLACE: o.mode = oris::OverrideMode::kReplace; break;
      case ORIS_OVERRIDE_ADD: o.mode = oris::OverrideMode::kAdd; break;
      case ORIS_OVERRIDE_MULTIPLY: o.mode = oris::OverrideMode::kMultiply; break;
      case ORIS_OVERRIDE_MUTE: o.mode = oris::OverrideMode::kMute; break;
      default:
        return fail(ORIS_ERROR_INVALID_ARGUMENT,
                    std::string(kFn) + ": mode " + std::to_string(enum_bits(override_->mode)) +
                        " is not an oris_override_mode");
    }
    o.value = override_->value;
    o.amount = override_->amount;
    if (override_->has_frames) o.frames = std::array<int, 2>{override_->first_frame, override_->last_frame};
    o.fade = {override_->fade_in, override_->fade_out};
    oris::Overrides previous = player->overrides;
    player->overrides.layers.back().overrides.push_back(std::move(o));
    return apply_overrides(kFn, player, std::move(previous));
  });
}

oris_status oris_player_clear_overrides(oris_player* player) {
  constexpr const char* kFn = "oris_player_clear_overrides";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    oris::Overrides previous = player->overrides;
    player->overrides.layers.back().overrides.clear();
    return apply_overrides(kFn, player, std::move(previous));
  });
}

oris_status oris_player_get_override_count(const oris_player* player, uint32_t* out_count) {
  constexpr const char* kFn = "oris_player_get_override_count";
  return guarded(kFn, [&] {
    if (player == nullptr || !player->player) return null_argument(kFn, "player");
    if (out_count == nullptr) return null_argument(kFn, "out_count");
    *out_count = static_cast<uint32_t>(player->overrides.layers.back().overrides.size());
    return succeed();
  });
}

}  // extern "C"
