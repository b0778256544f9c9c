// Wavefront OBJ meshes and OBJ-per-shape rigs (load_obj, load_obj_rig of rig_gltf_io.h).
//
// Only `v` and `f` records matter; everything else (vt, vn, g, o, s, usemtl, mtllib, comments) is
// skipped. The whole file is read into one buffer and numbers are parsed with std::from_chars (the
// time ICT's OBJs take: docs/benchmarks.md, "Rigs").
#include <Eigen/Core>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/rig_obj_io.h"

namespace oris::importer {

namespace {

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "an OBJ file, found a folder");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", std::string("a readable OBJ file (") + std::strerror(errno) + ")");
  std::string text;
  char chunk[1 << 16];
  size_t n;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) text.reserve(static_cast<size_t>(size));
  while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) text.append(chunk, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(path, "", "a readable OBJ file (reading failed)");
  return text;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

const char* skip_blanks(const char* p, const char* end) {
  while (p < end && is_blank(*p)) ++p;
  return p;
}

// What one OBJ holds: #V x 3 positions and, when asked for, #F x 3 fan-triangulated corners.
struct ObjData {
  std::vector<double> xyz;   // #V * 3
  std::vector<int> corners;  // #F * 3, 0-based
};

ObjData parse_obj(const std::string& path, std::string_view text, bool want_faces) {
  ObjData out;
  out.xyz.reserve(text.size() / 12);  // a "v" line is at least ~12 characters
  std::vector<int> polygon;
  long max_index = -1;  // the largest 0-based positive face reference, checked at the end
  size_t max_index_line = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  size_t line = 0;
  auto fail = [&](const std::string& expected) -> void {
    throw InputError(path, "line " + std::to_string(line), expected);
  };
  while (p < end) {
    ++line;
    const char* line_end = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!line_end) line_end = end;
    const char* q = skip_blanks(p, line_end);
    const char* next = line_end < end ? line_end + 1 : end;
    if (q + 1 < line_end && q[0] == 'v' && is_blank(q[1])) {
      q += 2;
      for (int k = 0; k < 3; ++k) {
        q = skip_blanks(q, line_end);
        if (q < line_end && *q == '+') ++q;
        double value = 0;
        const auto [after, ec] = std::from_chars(q, line_end, value);
        if (ec != std::errc() || !std::isfinite(value) || (after < line_end && !is_blank(*after)))
          fail("a vertex 'v x y z' with 3 finite numbers");
        out.xyz.push_back(value);
        q = after;
      }
    } else if (want_faces && q + 1 < line_end && q[0] == 'f' && is_blank(q[1])) {
      q += 2;
      polygon.clear();
      const long vertices_so_far = static_cast<long>(out.xyz.size() / 3);
      while ((q = skip_blanks(q, line_end)) < line_end) {
        long index = 0;
        const auto [after, ec] = std::from_chars(q, line_end, index);
        if (ec != std::errc() || index == 0 || (after < line_end && !is_blank(*after) && *after != '/'))
          fail("a face 'f v1 v2 v3 ...' of vertex numbers (v, v/vt, v/vt/vn or v//vn; 1-based or negative)");
        long zero_based;
        if (index > 0) {
          zero_based = index - 1;
          if (zero_based > max_index) {
            max_index = zero_based;
            max_index_line = line;
          }
        } else {
          zero_based = vertices_so_far + index;
          if (zero_based < 0)
            fail("a relative vertex number " + std::to_string(index) + " within -1..-" +
                 std::to_string(vertices_so_far));
        }
        if (zero_based > 0x7fffffff) fail("a vertex number below 2^31");
        polygon.push_back(static_cast<int>(zero_based));
        q = after;
        while (q < line_end && !is_blank(*q)) ++q;  // the /vt/vn part
      }
      if (polygon.size() < 3) fail("a face of at least 3 vertices, found " + std::to_string(polygon.size()));
      for (size_t i = 1; i + 1 < polygon.size(); ++i)  // fan: (0, i, i+1) keeps the polygon's winding
        out.corners.insert(out.corners.end(), {polygon[0], polygon[i], polygon[i + 1]});
    }
    p = next;
  }
  const long vertex_count = static_cast<long>(out.xyz.size() / 3);
  if (vertex_count == 0) throw InputError(path, "v", "at least one vertex ('v x y z' line), found none");
  if (max_index >= vertex_count) {
    line = max_index_line;
    fail("vertex numbers within 1.." + std::to_string(vertex_count) + ", found " + std::to_string(max_index + 1));
  }
  return out;
}

Vertices to_vertices(const std::vector<double>& xyz) {
  Vertices v(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  std::memcpy(v.data(), xyz.data(), xyz.size() * sizeof(double));
  return v;
}

}  // namespace

ObjMesh load_obj(const std::string& path) {
  const std::string text = read_whole_file(path);
  ObjData data = parse_obj(path, text, /*want_faces=*/true);
  ObjMesh mesh;
  mesh.positions = to_vertices(data.xyz);
  mesh.triangles.resize(static_cast<Eigen::Index>(data.corners.size() / 3), 3);
  if (!data.corners.empty()) std::memcpy(mesh.triangles.data(), data.corners.data(), data.corners.size() * sizeof(int));
  return mesh;
}

BlendshapeRig load_obj_rig(const std::string& neutral_obj, const std::vector<std::string>& shape_objs, double unit_m,
                           const std::function<void(size_t done, size_t total)>& on_file_read) {
  if (!(std::isfinite(unit_m) && unit_m > 0))
    throw InputError(neutral_obj, "unit_m", "a positive number of metres per unit, found " + std::to_string(unit_m));
  const size_t total = 1 + shape_objs.size();
  ObjMesh neutral = load_obj(neutral_obj);
  if (on_file_read) on_file_read(1, total);
  BlendshapeRig rig;
  rig.neutral = std::move(neutral.positions);
  rig.triangles = std::move(neutral.triangles);
  rig.unit_m = unit_m;
  rig.shape_names.reserve(shape_objs.size());
  rig.deltas.reserve(shape_objs.size());
  for (size_t s = 0; s < shape_objs.size(); ++s) {
    const std::string& path = shape_objs[s];
    const std::string name = std::filesystem::path(path).stem().string();
    if (rig.find_shape(name) >= 0) throw InputError(path, "", "a shape name used once; '" + name + "' is given twice");
    const std::string text = read_whole_file(path);
    const ObjData shape = parse_obj(path, text, /*want_faces=*/false);
    if (shape.xyz.size() != static_cast<size_t>(rig.neutral.size()))
      throw InputError(path, "v",
                       std::to_string(rig.vertex_count()) + " vertices like the neutral " + neutral_obj + ", found " +
                           std::to_string(shape.xyz.size() / 3));
    rig.shape_names.push_back(name);
    rig.deltas.push_back(to_vertices(shape.xyz) - rig.neutral);
    if (on_file_read) on_file_read(s + 2, total);
  }
  return rig;
}

}  // namespace oris::importer
