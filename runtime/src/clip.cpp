// The runtime clip: validation and the per-node evaluation layout (sdk/include/oris/runtime/clip.h,
// node_layout.h).
#include "oris/runtime/clip.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "node_layout.h"

namespace oris::runtime {

namespace {

// Gaps of at most this many unmoved vertices inside a target are filled with zero deltas, so a target
// is a few long contiguous runs (a zero multiply-add costs less than starting a run).
constexpr uint32_t kMaxRunGapVertices = 8;

bool all_finite(const std::vector<float>& v, size_t* bad) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      *bad = i;
      return false;
    }
  return true;
}

std::string node_prefix(size_t n, const NodeData& node) {
  return "nodes[" + std::to_string(n) + "] (" + node.name + "): ";
}

// "" when `indices` are strictly increasing and < limit, else the problem at `field`[i].
std::string check_increasing(const uint32_t* indices, size_t count, size_t limit, const std::string& field,
                             size_t index_base) {
  for (size_t i = 0; i < count; ++i) {
    const std::string at = field + "[" + std::to_string(index_base + i) + "]: " + std::to_string(indices[i]);
    if (indices[i] >= limit) return at + " >= vertex count " + std::to_string(limit);
    if (i > 0 && indices[i] <= indices[i - 1]) return at + " not above the previous " + std::to_string(indices[i - 1]);
  }
  return "";
}

// "STEP", "LINEAR", "CUBICSPLINE".
const char* interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kStep:
      return "STEP";
    case Interpolation::kLinear:
      return "LINEAR";
    case Interpolation::kCubicSpline:
      return "CUBICSPLINE";
  }
  return "?";
}

std::string validate_track(const WeightTrack& track, size_t targets) {
  if (track.times.empty()) return "weights.times: expected at least one key";
  size_t bad = 0;
  if (!all_finite(track.times, &bad)) return "weights.times[" + std::to_string(bad) + "]: expected a finite time";
  for (size_t k = 1; k < track.times.size(); ++k)
    if (!(track.times[k] > track.times[k - 1]))
      return "weights.times[" + std::to_string(k) + "]: expected strictly increasing key times";
  const size_t per_key = (track.interpolation == Interpolation::kCubicSpline ? 3 : 1) * targets;
  if (track.values.size() != track.times.size() * per_key)
    return "weights.values: expected " + std::to_string(track.times.size()) + " keys x " +
           (track.interpolation == Interpolation::kCubicSpline ? "3 x " : "") + std::to_string(targets) +
           " targets = " + std::to_string(track.times.size() * per_key) + " floats (" +
           interpolation_name(track.interpolation) + "), got " + std::to_string(track.values.size());
  if (!all_finite(track.values, &bad)) return "weights.values[" + std::to_string(bad) + "]: expected a finite value";
  return "";
}

std::string validate_targets(const MorphTargets& t, size_t vertex_count) {
  std::set<std::string> names;
  for (size_t k = 0; k < t.names.size(); ++k) {
    if (t.names[k].empty()) return "targets.names[" + std::to_string(k) + "]: expected a non-empty name";
    if (!names.insert(t.names[k]).second)
      return "targets.names[" + std::to_string(k) + "]: \"" + t.names[k] + "\" appears twice";
  }
  if (t.offsets.size() != t.names.size() + 1)
    return "targets.offsets: expected #targets + 1 = " + std::to_string(t.names.size() + 1) + " offsets, got " +
           std::to_string(t.offsets.size());
  if (t.offsets[0] != 0) return "targets.offsets[0]: expected 0";
  for (size_t k = 1; k < t.offsets.size(); ++k)
    if (t.offsets[k] < t.offsets[k - 1]) return "targets.offsets[" + std::to_string(k) + "]: expected non-decreasing offsets";
  if (t.offsets.back() != t.vertices.size())
    return "targets.offsets[" + std::to_string(t.names.size()) + "]: expected " + std::to_string(t.vertices.size()) +
           " (targets.vertices' size), got " + std::to_string(t.offsets.back());
  // The run layout holds at most 3 (1 + kMaxRunGapVertices) + kRunBlockFloats codes per entry (gaps and
  // padding), indexed by uint32.
  constexpr uint32_t kMaxCodesPerEntry = 3 * (1 + kMaxRunGapVertices) + NodeLayout::kRunBlockFloats;
  if (t.vertices.size() > std::numeric_limits<uint32_t>::max() / kMaxCodesPerEntry)
    return "targets.vertices: " + std::to_string(t.vertices.size()) + " entries, expected fewer than " +
           std::to_string(std::numeric_limits<uint32_t>::max() / kMaxCodesPerEntry);
  if (t.deltas.size() != 3 * t.vertices.size())
    return "targets.deltas: expected 3 x " + std::to_string(t.vertices.size()) + " floats, got " +
           std::to_string(t.deltas.size());
  size_t bad = 0;
  if (!all_finite(t.deltas, &bad)) return "targets.deltas[" + std::to_string(bad) + "]: expected a finite delta";
  for (size_t k = 0; k < t.names.size(); ++k) {
    const std::string problem = check_increasing(t.vertices.data() + t.offsets[k], t.offsets[k + 1] - t.offsets[k],
                                                 vertex_count, "targets.vertices", t.offsets[k]);
    if (!problem.empty()) return problem + " (target " + t.names[k] + ")";
  }
  return "";
}

std::string validate_correctives(const NodeCorrectives& c, size_t vertex_count, int frame_count) {
  const bool has_stream = !c.stream.empty(), has_raw = !c.raw.empty();
  if (!c.present()) {
    if (has_stream || has_raw) return "correctives.vertices: expected the corrective vertices with the deltas";
    return "";
  }
  std::string problem = check_increasing(c.vertices.data(), c.vertices.size(), vertex_count, "correctives.vertices", 0);
  if (!problem.empty()) return problem;
  const size_t cv = c.vertices.size();
  if (has_stream == has_raw) return "correctives: expected either a stream or raw deltas";
  if (has_stream) {
    if (size_t(c.stream.frame_count()) != size_t(frame_count))
      return "correctives.stream: " + std::to_string(c.stream.frame_count()) + " frames, expected frame_count " +
             std::to_string(frame_count);
    if (size_t(c.stream.vertex_count()) != cv)
      return "correctives.stream: " + std::to_string(c.stream.vertex_count()) + " vertices, expected " +
             std::to_string(cv) + " (correctives.vertices)";
    return "";
  }
  if (c.raw.size() != size_t(frame_count) * cv * 3)
    return "correctives.raw: expected frame_count x #C x 3 = " + std::to_string(size_t(frame_count) * cv * 3) +
           " floats, got " + std::to_string(c.raw.size());
  size_t bad = 0;
  if (!all_finite(c.raw, &bad)) return "correctives.raw[" + std::to_string(bad) + "]: expected a finite delta";
  return "";
}

std::string validate_node(const NodeData& node, int frame_count) {
  if (node.name.empty()) return "name: expected a non-empty node name";
  if (node.positions.empty() || node.positions.size() % 3 != 0)
    return "positions: expected #V x 3 floats with #V >= 1, got " + std::to_string(node.positions.size());
  const size_t vertex_count = node.positions.size() / 3;
  if (vertex_count > (std::numeric_limits<uint32_t>::max() - 3) / 3)
    return "positions: " + std::to_string(vertex_count) + " vertices, expected fewer than 2^30";
  size_t bad = 0;
  if (!all_finite(node.positions, &bad)) return "positions[" + std::to_string(bad) + "]: expected a finite position";
  if (node.triangles.size() % 3 != 0)
    return "triangles: expected #F x 3 indices, got " + std::to_string(node.triangles.size());
  for (size_t i = 0; i < node.triangles.size(); ++i)
    if (node.triangles[i] >= vertex_count)
      return "triangles[" + std::to_string(i) + "]: " + std::to_string(node.triangles[i]) + " >= vertex count " +
             std::to_string(vertex_count);
  std::string problem = validate_targets(node.targets, vertex_count);
  if (problem.empty()) problem = validate_track(node.weights, node.targets.count());
  if (problem.empty()) problem = validate_correctives(node.correctives, vertex_count, frame_count);
  return problem;
}

void cross_add(const float* p0, const float* p1, const float* p2, float* sum) {
  const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  sum[0] += e1[1] * e2[2] - e1[2] * e2[1];
  sum[1] += e1[2] * e2[0] - e1[0] * e2[2];
  sum[2] += e1[0] * e2[1] - e1[1] * e2[0];
}

// Largest |component| of entries [begin, end) of t's deltas, metres.
float max_abs_delta(const MorphTargets& t, uint32_t begin, uint32_t end) {
  float m = 0;
  for (size_t j = 3 * size_t(begin); j < 3 * size_t(end); ++j) m = std::max(m, std::fabs(t.deltas[j]));
  return m;
}

// d / scale rounded to the nearest integer code in [-limit, limit] (|d| <= limit x scale by
// construction; clamped anyway).
int quantize(float d, float scale, int limit = 32767) {
  const long code = std::lround(double(d) / double(scale));
  return int(std::max(-long(limit), std::min(long(limit), code)));
}

// One run before it joins the layout: floats [first, first + count) of target `target`'s dense
// deltas `dense` (metres), in tile `tile`, with kind 8, 16 or 32 (int8, int16 or float codes).
struct PendingRun {
  uint32_t tile, target, first, count;
  int kind;
  float scale;
  std::vector<float> deltas;  // count floats
};

// The kind and scale of a run whose largest |component| is run_max > 0, for a target whose coarsest
// step is `coarse`: int8 when it is at most 127 coarse steps, int16 at most 32767 (their step
// run_max / 127 or / 32767 is then at most the coarse step, so the bound is the same), float above
// (a delta over kMaxQuantizedDeltaM) or when too small for a normal float scale.
void pick_kind(float run_max, float coarse, int* kind, float* scale) {
  const bool tiny = !(run_max / 127.0f >= std::numeric_limits<float>::min());
  *kind = tiny ? 32 : run_max <= 127.0f * coarse ? 8 : run_max <= 32767.0f * coarse ? 16 : 32;
  *scale = *kind == 32 ? 1.0f : run_max / float(*kind == 8 ? 127 : 32767);
}

// Appends target k's runs to `pending` and flags the vertices they move. A run is the target's kept
// entries with gaps of at most kMaxRunGapVertices unmoved vertices, cut at tile boundaries, padded
// with zeros to whole blocks of NodeLayout::kRunBlockFloats inside its tile (moved back from the end
// of the mesh where needed; a mesh of fewer floats is not padded), then cut again where its blocks
// change between "holds a component over 32767 coarse steps" (float codes) and not (int8 or int16).
void add_target_runs(const MorphTargets& t, size_t k, size_t vertex_count, const std::vector<char>& left_out,
                     NodeLayout& layout, std::vector<PendingRun>& pending, std::vector<char>& moving) {
  const uint32_t begin = t.offsets[k], end = t.offsets[k + 1];
  const float target_max = max_abs_delta(t, begin, end);
  const float quantized_max = std::min(target_max, NodeLayout::kMaxQuantizedDeltaM);
  const float coarse = quantized_max / 32767.0f;
  if (!(coarse >= std::numeric_limits<float>::min())) {  // all zero, or below 4e-34 m: left out whole
    layout.target_max_error_m.push_back(target_max);
    layout.target_negligible_weight.push_back(0.0f);
    return;
  }
  layout.target_max_error_m.push_back(quantized_max / 65534.0f);
  layout.target_negligible_weight.push_back(quantized_max / 65534.0f / target_max);
  std::vector<uint32_t> kept;  // every entry that moves its vertex and is not left out
  for (uint32_t e = begin; e < end; ++e)
    if (!left_out[e] &&
        (t.deltas[3 * size_t(e)] != 0 || t.deltas[3 * size_t(e) + 1] != 0 || t.deltas[3 * size_t(e) + 2] != 0))
      kept.push_back(e);
  const uint32_t mesh_floats = uint32_t(3 * vertex_count);
  const uint32_t block = NodeLayout::kRunBlockFloats;
  for (size_t i = 0; i < kept.size();) {
    const uint32_t tile = t.vertices[kept[i]] / NodeLayout::kTileVertices;
    size_t last = i;
    while (last + 1 < kept.size() && t.vertices[kept[last + 1]] - t.vertices[kept[last]] <= kMaxRunGapVertices + 1 &&
           t.vertices[kept[last + 1]] / NodeLayout::kTileVertices == tile)
      ++last;
    const uint32_t first_used = 3 * t.vertices[kept[i]], end_used = 3 * t.vertices[kept[last]] + 3;
    const uint32_t tile_end = std::min(mesh_floats, 3 * (tile + 1) * NodeLayout::kTileVertices);
    uint32_t count = end_used - first_used, first = first_used;
    if (mesh_floats >= block) {
      count = (count + block - 1) / block * block;
      first = std::min(first_used, tile_end - std::min(tile_end, count));
      count = std::min(count, mesh_floats - first);
    }
    std::vector<float> dense(count, 0.0f);
    for (size_t r = i; r <= last; ++r) {
      const uint32_t e = kept[r], v = t.vertices[e];
      for (int j = 0; j < 3; ++j) dense[3 * v + j - first] = t.deltas[3 * size_t(e) + j];
      moving[v] = 1;
    }
    // Cut into segments of whole blocks that all need float codes or all fit in int16.
    for (uint32_t s = 0; s < count;) {
      auto block_is_float = [&](uint32_t b0) {
        for (uint32_t f = b0; f < std::min(count, b0 + block); ++f)
          if (std::fabs(dense[f]) > 32767.0f * coarse) return true;
        return false;
      };
      const bool is_float = block_is_float(s);
      uint32_t e = std::min(count, s + block);
      while (e < count && block_is_float(e) == is_float) e = std::min(count, e + block);
      float segment_max = 0;
      for (uint32_t f = s; f < e; ++f) segment_max = std::max(segment_max, std::fabs(dense[f]));
      if (segment_max > 0) {
        PendingRun run{tile, uint32_t(k), first + s, e - s, 32, 1.0f, {dense.begin() + s, dense.begin() + e}};
        pick_kind(segment_max, coarse, &run.kind, &run.scale);
        pending.push_back(std::move(run));
      }
      s = e;
    }
    i = last + 1;
  }
}

// Per entry of t: 1 where it is left out of the runs. At each vertex the entries are taken smallest
// first (by largest |component|) while their sizes add up to at most kLeftOutBudgetM, so leaving them
// out moves no vertex by more than that times the largest |weight|.
std::vector<char> left_out_entries(const MorphTargets& t, size_t vertex_count) {
  std::vector<uint32_t> start(vertex_count + 1, 0);  // entries by vertex (counting sort)
  for (uint32_t v : t.vertices) ++start[v + 1];
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> by_vertex(t.vertices.size()), fill(start.begin(), start.end() - 1);
  for (uint32_t e = 0; e < t.vertices.size(); ++e) by_vertex[fill[t.vertices[e]]++] = e;
  std::vector<char> left_out(t.vertices.size(), 0);
  std::vector<std::pair<float, uint32_t>> sizes;
  for (size_t v = 0; v < vertex_count; ++v) {
    sizes.clear();
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) sizes.push_back({max_abs_delta(t, by_vertex[i], by_vertex[i] + 1), by_vertex[i]});
    std::sort(sizes.begin(), sizes.end());
    double total = 0;
    for (const auto& [size, e] : sizes) {
      if (total + double(size) > double(NodeLayout::kLeftOutBudgetM)) break;
      total += double(size);
      left_out[e] = 1;
    }
  }
  return left_out;
}

// The pending runs into the layout's three kinds, tile by tile (target order within a tile).
void emit_runs(std::vector<PendingRun>& pending, size_t tile_count, NodeLayout& layout) {
  std::stable_sort(pending.begin(), pending.end(),
                   [](const PendingRun& a, const PendingRun& b) { return a.tile < b.tile; });
  layout.tile_run_offsets.assign(1, 0);
  layout.tile_run8_offsets.assign(1, 0);
  layout.tile_float_run_offsets.assign(1, 0);
  size_t next = 0;
  for (size_t tile = 0; tile < tile_count; ++tile) {
    for (; next < pending.size() && pending[next].tile == tile; ++next) {
      const PendingRun& p = pending[next];
      const size_t offset = p.kind == 8 ? layout.run_codes8.size() : p.kind == 16 ? layout.run_codes.size()
                                                                                : layout.float_run_deltas.size();
      const NodeLayout::Run run{p.first, p.count, uint32_t(offset), p.scale, p.target};
      for (float d : p.deltas) {
        if (p.kind == 8)
          layout.run_codes8.push_back(int8_t(quantize(d, p.scale, 127)));
        else if (p.kind == 16)
          layout.run_codes.push_back(int16_t(quantize(d, p.scale, 32767)));
        else
          layout.float_run_deltas.push_back(d);
      }
      (p.kind == 8 ? layout.runs8 : p.kind == 16 ? layout.runs : layout.float_runs).push_back(run);
    }
    layout.tile_run_offsets.push_back(uint32_t(layout.runs.size()));
    layout.tile_run8_offsets.push_back(uint32_t(layout.runs8.size()));
    layout.tile_float_run_offsets.push_back(uint32_t(layout.float_runs.size()));
  }
}

// NodeLayout::moving_quads and moving_triangles from the moving triangles (#D x 3, mesh order): a
// triangle and the next one make a quad when the second runs along one of the first's edges backwards
// (x -> y in the first, y -> x in the second: same winding); a triangle that pairs with neither
// neighbour stays a triangle.
void pair_moving_triangles(const std::vector<uint32_t>& tris, NodeLayout& layout) {
  const size_t count = tris.size() / 3;
  for (size_t f = 0; f < count; ++f) {
    const uint32_t* t1 = &tris[3 * f];
    bool paired = false;
    if (f + 1 < count) {
      const uint32_t* t2 = &tris[3 * f + 3];
      for (int i = 0; i < 3 && !paired; ++i) {
        const uint32_t x = t1[i], y = t1[(i + 1) % 3], u1 = t1[(i + 2) % 3];
        for (int j = 0; j < 3 && !paired; ++j) {
          if (t2[j] != y || t2[(j + 1) % 3] != x) continue;
          const uint32_t u2 = t2[(j + 2) % 3];
          layout.moving_quads.insert(layout.moving_quads.end(), {y, u1, x, u2});  // (y, u1, x), (y, x, u2)
          paired = true;
        }
      }
    }
    if (paired)
      ++f;
    else
      layout.moving_triangles.insert(layout.moving_triangles.end(), t1, t1 + 3);
  }
}

NodeLayout derive_layout(const NodeData& node) {
  NodeLayout layout;
  const MorphTargets& t = node.targets;
  const size_t vertex_count = node.positions.size() / 3;
  const size_t tile_count = (vertex_count + NodeLayout::kTileVertices - 1) / NodeLayout::kTileVertices;
  std::vector<char> moving(vertex_count, 0);
  std::vector<PendingRun> pending;
  const std::vector<char> left_out = left_out_entries(t, vertex_count);
  for (size_t k = 0; k < t.count(); ++k) add_target_runs(t, k, vertex_count, left_out, layout, pending, moving);
  emit_runs(pending, tile_count, layout);
  layout.tile_corrective_offsets.assign(1, 0);
  const std::vector<uint32_t>& cv = node.correctives.vertices;
  for (size_t tile = 0, i = 0; tile < tile_count; ++tile) {
    while (i < cv.size() && cv[i] < (tile + 1) * NodeLayout::kTileVertices) ++i;
    layout.tile_corrective_offsets.push_back(uint32_t(i));
  }
  for (uint32_t v : node.correctives.vertices) moving[v] = 1;

  // Neutral normals, and the split of the triangles into moving and static ones.
  std::vector<float> sums(vertex_count * 3, 0.0f), static_sums(vertex_count * 3, 0.0f);
  std::vector<char> normal_changes(vertex_count, 0);
  std::vector<uint32_t> moving_triangles;  // #D x 3, mesh order
  const float* p = node.positions.data();
  for (size_t f = 0; f + 2 < node.triangles.size(); f += 3) {
    const uint32_t a = node.triangles[f], b = node.triangles[f + 1], c = node.triangles[f + 2];
    float n[3] = {0, 0, 0};
    cross_add(p + 3 * a, p + 3 * b, p + 3 * c, n);
    const bool moves = moving[a] || moving[b] || moving[c];
    for (uint32_t v : {a, b, c}) {
      for (int i = 0; i < 3; ++i) (moves ? sums : static_sums)[3 * v + i] += n[i];
      if (moves) normal_changes[v] = 1;
    }
    if (moves) moving_triangles.insert(moving_triangles.end(), {a, b, c});
  }
  pair_moving_triangles(moving_triangles, layout);
  const uint32_t last = uint32_t(vertex_count - 1);
  layout.moving_triangles_use_last_vertex =
      std::find(moving_triangles.begin(), moving_triangles.end(), last) != moving_triangles.end();
  layout.neutral_normals.resize(vertex_count * 3);
  for (size_t v = 0; v < vertex_count; ++v) {
    float s[3];
    for (int i = 0; i < 3; ++i) s[i] = sums[3 * v + i] + static_sums[3 * v + i];
    const float length2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    const float inverse = length2 > 0 ? 1.0f / std::sqrt(length2) : 0.0f;
    for (int i = 0; i < 3; ++i) layout.neutral_normals[3 * v + i] = length2 > 0 ? s[i] * inverse : (i == 2 ? 1.0f : 0.0f);
    if (normal_changes[v]) layout.normal_vertices.push_back(uint32_t(v));
  }
  for (size_t v = 0; v < vertex_count;) {  // runs of equal normal_changes
    size_t end = v + 1;
    while (end < vertex_count && normal_changes[end] == normal_changes[v]) ++end;
    std::vector<uint32_t>& runs = normal_changes[v] ? layout.normal_vertex_runs : layout.neutral_normal_runs;
    runs.insert(runs.end(), {uint32_t(v), uint32_t(end - v)});
    v = end;
  }
  for (uint32_t v : layout.normal_vertices) {
    const float* sum = &static_sums[3 * size_t(v)];
    if (sum[0] == 0 && sum[1] == 0 && sum[2] == 0) continue;
    layout.normal_static_vertices.push_back(v);
    layout.normal_static_sums.insert(layout.normal_static_sums.end(), sum, sum + 3);
  }
  return layout;
}
}  // namespace

MorphTargets sparse_morph_targets(std::vector<std::string> names, const std::vector<std::vector<float>>& dense) {
  MorphTargets t;
  t.names = std::move(names);
  t.offsets.push_back(0);
  for (const std::vector<float>& d : dense) {
    for (size_t v = 0; 3 * v + 2 < d.size(); ++v)
      if (d[3 * v] != 0 || d[3 * v + 1] != 0 || d[3 * v + 2] != 0) {
        t.vertices.push_back(uint32_t(v));
        t.deltas.insert(t.deltas.end(), {d[3 * v], d[3 * v + 1], d[3 * v + 2]});
      }
    t.offsets.push_back(uint32_t(t.vertices.size()));
  }
  return t;
}

const NodeLayout& node_layout(const ClipNode& node) { return *node.layout_; }

int ClipNode::find_target(const std::string& name) const {
  const auto& names = data_.targets.names;
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return int(k);
  return -1;
}

namespace {

// The checks of Clip::create: "" when `data` is valid, else what is wrong.
std::string validate_clip_data(const ClipData& data) {
  if (!std::isfinite(data.fps) || !(data.fps > 0)) return "fps: expected a finite rate > 0";
  if (data.frame_count < 1) return "frame_count: expected at least 1 sample, got " + std::to_string(data.frame_count);
  if (data.start_frame < data.time_origin_frame)
    return "start_frame: " + std::to_string(data.start_frame) + ", expected >= time_origin_frame " +
           std::to_string(data.time_origin_frame);
  if (data.nodes.empty()) return "nodes: expected at least one node";
  std::set<std::string> names;
  for (size_t n = 0; n < data.nodes.size(); ++n) {
    const NodeData& node = data.nodes[n];
    const std::string problem = validate_node(node, data.frame_count);
    if (!problem.empty()) return node_prefix(n, node) + problem;
    if (!names.insert(node.name).second) return node_prefix(n, node) + "name: appears twice in the clip";
  }
  return "";
}

}  // namespace

std::shared_ptr<const Clip> Clip::create(ClipData data, std::string* error) {
  const std::string problem = validate_clip_data(data);
  if (!problem.empty()) {
    if (error) *error = problem;
    return nullptr;
  }
  std::shared_ptr<Clip> clip(new Clip());
  clip->fps_ = data.fps;
  clip->time_origin_frame_ = data.time_origin_frame;
  clip->start_frame_ = data.start_frame;
  clip->frame_count_ = data.frame_count;
  clip->nodes_.resize(data.nodes.size());
  for (size_t n = 0; n < data.nodes.size(); ++n) {
    clip->nodes_[n].layout_ = std::make_shared<const NodeLayout>(derive_layout(data.nodes[n]));
    clip->nodes_[n].data_ = std::move(data.nodes[n]);
  }
  return clip;
}

double Clip::sample_at(double time_s) const {
  const double s = time_s * fps_ + double(time_origin_frame_ - start_frame_);
  if (!(s > 0)) return 0.0;  // also NaN
  return std::min(s, double(frame_count_ - 1));
}

int Clip::find_node(const std::string& name) const {
  for (size_t n = 0; n < nodes_.size(); ++n)
    if (nodes_[n].name() == name) return int(n);
  return -1;
}

std::vector<std::string> Clip::node_names() const {
  std::vector<std::string> names;
  for (const ClipNode& node : nodes_) names.push_back(node.name());
  return names;
}

}  // namespace oris::runtime
