// Reading, checking and writing `oris.rig` (spec/formats.md). load_rig is in load_rig.cpp.
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

using json::element_path;
using json::JsonField;
using json::member_path;

constexpr const char* kFormat = "oris.rig";
constexpr int kVersion = 1;
constexpr double kWeightSumTolerance = 1e-6;

bool is_contour_name(const std::string& name) {
  return std::any_of(kContourNames.begin(), kContourNames.end(), [&](const char* c) { return name == c; });
}

std::string contour_name_list() {
  std::string s;
  for (const char* c : kContourNames) s += (s.empty() ? "" : ", ") + std::string(c);
  return s;
}

// The eye a lid contour belongs to ("L" for lid_upper_L), empty for the lips.
std::string eye_of_contour(const std::string& name) {
  if (name.rfind("lid_", 0) != 0) return "";
  return name.substr(name.size() - 1);
}

std::string contour_path(const std::string& name) {
  return member_path("contours", name);
}
std::string candidate_path(const std::string& name, size_t c) {
  return element_path(member_path(contour_path(name), "candidates"), c);
}

// ---- Parsing (types) ----

std::pair<double, double> parse_bound(const JsonField& f) {
  const auto b = f.as_double_array<2>();
  return {b[0], b[1]};
}

MarkerPoint parse_marker(const JsonField& f) {
  MarkerPoint m;
  m.name = f.required("name").as_nonempty_string();
  const JsonField vertices = f.required("vertices");
  vertices.expect_array_size(3);
  for (size_t k = 0; k < 3; ++k) m.vertices[k] = vertices.element(k).as_nonnegative_int();
  m.weights = f.required("weights").as_double_array<3>();
  return m;
}

Contour parse_contour(const JsonField& f) {
  Contour contour;
  const JsonField candidates = f.required("candidates");
  candidates.expect_min_array_size(1, "candidate");
  for (size_t c = 0; c < candidates.array_size(); ++c) {
    const JsonField cf = candidates.element(c);
    ContourCandidate candidate;
    const JsonField vertices = cf.required("vertices");
    vertices.expect_min_array_size(2, "vertices");
    candidate.vertices = vertices.as_nonnegative_int_array();
    if (auto middle = cf.optional("middle")) candidate.middle = middle->as_int();
    contour.candidates.push_back(std::move(candidate));
  }
  if (auto eye = f.optional("eye")) contour.eye = eye->as_string();
  return contour;
}

Cornea parse_cornea(const JsonField& f) {
  Cornea cornea;
  const auto c = f.required("cornea_center").as_double_array<3>();
  cornea.center = Eigen::Vector3d(c[0], c[1], c[2]);
  cornea.radius = f.required("cornea_radius").as_double();
  return cornea;
}

// ---- Checks that need no mesh ----

void check_bound(const std::pair<double, double>& b, const std::string& file, const std::string& path) {
  if (!std::isfinite(b.first) || !std::isfinite(b.second))
    throw InputError(file, path, "expected finite bounds [lo, hi]");
  if (b.first > b.second)
    throw InputError(file, path,
                     "expected bounds [lo, hi] with lo <= hi, got [" + message_number(b.first) + ", " + message_number(b.second) + "]");
}

void check_index(int index, const std::string& file, const std::string& path) {
  if (index < 0) throw InputError(file, path, "expected an index >= 0, got " + std::to_string(index));
}

void check_indices(const std::vector<int>& indices, const std::string& file, const std::string& path) {
  for (size_t i = 0; i < indices.size(); ++i) check_index(indices[i], file, element_path(path, i));
}

void check_markers(const std::vector<MarkerPoint>& markers, const std::string& file) {
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < markers.size(); ++i) {
    const MarkerPoint& m = markers[i];
    const std::string path = element_path("markers", i);
    if (m.name.empty()) throw InputError(file, member_path(path, "name"), "expected a non-empty marker name");
    if (auto [it, inserted] = seen.emplace(m.name, i); !inserted)
      throw InputError(
          file, member_path(path, "name"),
          "expected unique marker names, \"" + m.name + "\" is also markers[" + std::to_string(it->second) + "]");
    for (size_t k = 0; k < 3; ++k) check_index(m.vertices[k], file, element_path(member_path(path, "vertices"), k));
    if (m.vertices[0] == m.vertices[1] || m.vertices[1] == m.vertices[2] || m.vertices[0] == m.vertices[2])
      throw InputError(file, member_path(path, "vertices"), "expected the 3 distinct vertices of a triangle");
    double sum = 0.0;
    for (size_t k = 0; k < 3; ++k) {
      const double w = m.weights[k];
      const std::string wpath = element_path(member_path(path, "weights"), k);
      if (!std::isfinite(w)) throw InputError(file, wpath, "expected a finite barycentric weight");
      if (w < -kWeightSumTolerance || w > 1.0 + kWeightSumTolerance)
        throw InputError(file, wpath, "expected a barycentric weight in [0, 1], got " + message_number(w));
      sum += w;
    }
    if (std::abs(sum - 1.0) > kWeightSumTolerance)
      throw InputError(file, member_path(path, "weights"),
                       "expected barycentric weights that sum to 1, got sum " + message_number(sum));
  }
}

void check_contours(const RigDescription& desc, const std::string& file) {
  for (const auto& [name, contour] : desc.contours) {
    const std::string path = contour_path(name);
    if (!is_contour_name(name))
      throw InputError(
          file, path, "expected a contour name, one of " + contour_name_list() + " (unknown contour \"" + name + "\")");
    if (contour.candidates.empty())
      throw InputError(file, member_path(path, "candidates"), "expected at least 1 candidate");
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      const ContourCandidate& candidate = contour.candidates[c];
      const std::string cpath = candidate_path(name, c);
      if (candidate.vertices.size() < 2)
        throw InputError(file, member_path(cpath, "vertices"),
                         "expected at least 2 vertices, got " + std::to_string(candidate.vertices.size()));
      check_indices(candidate.vertices, file, member_path(cpath, "vertices"));
      const int n = static_cast<int>(candidate.vertices.size());
      if (candidate.middle != -1 && (candidate.middle < 0 || candidate.middle >= n))
        throw InputError(file, member_path(cpath, "middle"),
                         "expected an index into the candidate's " + std::to_string(n) + " vertices (0.." +
                             std::to_string(n - 1) + "), got " + std::to_string(candidate.middle));
    }
    const std::string eye = eye_of_contour(name);
    if (eye.empty() && !contour.eye.empty())
      throw InputError(file, member_path(path, "eye"), "expected no eye on a lip contour, got \"" + contour.eye + "\"");
    if (!eye.empty()) {
      if (contour.eye.empty())
        throw InputError(file, member_path(path, "eye"), "expected \"" + eye + "\" (a lid contour needs its eye)");
      if (contour.eye != eye)
        throw InputError(file, member_path(path, "eye"),
                         "expected \"" + eye + "\" for " + name + ", got \"" + contour.eye + "\"");
      if (!desc.eyes.count(eye))
        throw InputError(file, member_path(path, "eye"),
                         "expected eye \"" + eye + "\" in eyes (its lids slide on its cornea)");
    }
  }
  const bool upper = desc.contours.count("lip_upper") > 0, lower = desc.contours.count("lip_lower") > 0;
  if (upper != lower)
    throw InputError(
        file, "contours",
        std::string("expected both lip_upper and lip_lower, got only ") + (upper ? "lip_upper" : "lip_lower"));
}

void check_eyes(const RigDescription& desc, const std::string& file) {
  for (const auto& [name, cornea] : desc.eyes) {
    const std::string path = member_path("eyes", name);
    if (name != "L" && name != "R") throw InputError(file, path, "expected eye \"L\" or \"R\", got \"" + name + "\"");
    if (!cornea.center.allFinite())
      throw InputError(file, member_path(path, "cornea_center"), "expected a finite point");
    if (!std::isfinite(cornea.radius) || cornea.radius <= 0.0)
      throw InputError(file, member_path(path, "cornea_radius"),
                       "expected a radius > 0 (rig units), got " + message_number(cornea.radius));
  }
}

// Everything that can be checked without the mesh.
void check_description(const RigDescription& desc, const std::string& file) {
  if (desc.mesh.empty()) throw InputError(file, "mesh", "expected the glTF file name of the rig mesh");
  if (!std::isfinite(desc.unit_m) || desc.unit_m <= 0.0)
    throw InputError(file, "unit_m", "expected metres per rig unit > 0, got " + message_number(desc.unit_m));
  check_bound(desc.default_bounds, file, "weight_bounds.default");
  for (const auto& [name, bound] : desc.shape_bounds) {
    if (name.empty() || name == "default") throw InputError(file, "weight_bounds", "expected shape names as keys");
    check_bound(bound, file, member_path("weight_bounds", name));
  }
  check_markers(desc.markers, file);
  check_eyes(desc, file);
  check_contours(desc, file);
  if (desc.corrective_vertices) {
    if (desc.corrective_vertices->empty())
      throw InputError(file, "corrective_vertices",
                       "expected at least one vertex the corrective may move (leave the field out for all vertices, "
                       "or solve with --no-correctives)");
    check_indices(*desc.corrective_vertices, file, "corrective_vertices");
  }
  check_indices(desc.fixed_vertices, file, "fixed_vertices");
  for (const auto& [name, vertices] : desc.regions) {
    if (name.empty()) throw InputError(file, "regions", "expected non-empty region names");
    check_indices(vertices, file, member_path("regions", name));
  }
}

// ---- Checks against the mesh ----

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

struct MeshLookup {
  std::vector<std::uint64_t> edges;           // sorted edge keys
  std::vector<std::array<int, 3>> triangles;  // each sorted, all sorted

  explicit MeshLookup(const Triangles& f) {
    edges.reserve(static_cast<size_t>(f.rows()) * 3);
    triangles.reserve(static_cast<size_t>(f.rows()));
    for (Eigen::Index t = 0; t < f.rows(); ++t) {
      std::array<int, 3> tri{f(t, 0), f(t, 1), f(t, 2)};
      for (int k = 0; k < 3; ++k) edges.push_back(edge_key(tri[k], tri[(k + 1) % 3]));
      std::sort(tri.begin(), tri.end());
      triangles.push_back(tri);
    }
    std::sort(edges.begin(), edges.end());
    std::sort(triangles.begin(), triangles.end());
  }
  bool has_edge(int a, int b) const { return std::binary_search(edges.begin(), edges.end(), edge_key(a, b)); }
  bool has_triangle(std::array<int, 3> tri) const {
    std::sort(tri.begin(), tri.end());
    return std::binary_search(triangles.begin(), triangles.end(), tri);
  }
};

void check_below(const std::vector<int>& indices, int vertex_count, const std::string& file, const std::string& path) {
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= vertex_count)
      throw InputError(file, element_path(path, i),
                       "expected a vertex index < " + std::to_string(vertex_count) + " (the mesh has " +
                           std::to_string(vertex_count) + " vertices), got " + std::to_string(indices[i]));
}

// ---- Writing ----

nlohmann::ordered_json bound_json(const std::pair<double, double>& b) {
  return nlohmann::ordered_json::array({b.first, b.second});
}

}  // namespace

RigDescription parse_rig_description(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const JsonField root(doc, path_for_errors, "");
  json::check_header(root, kFormat, kVersion);

  RigDescription desc;
  desc.mesh = root.required("mesh").as_nonempty_string();
  if (auto f = root.optional("mesh_name")) desc.mesh_name = f->as_string();
  desc.unit_m = root.required("unit_m").as_double();
  if (auto bounds = root.optional("weight_bounds")) {
    for (const std::string& name : bounds->keys()) {
      const auto b = parse_bound(bounds->required(name));
      if (name == "default")
        desc.default_bounds = b;
      else
        desc.shape_bounds[name] = b;
    }
  }
  if (auto markers = root.optional("markers"))
    for (size_t i = 0; i < markers->array_size(); ++i) desc.markers.push_back(parse_marker(markers->element(i)));
  if (auto contours = root.optional("contours"))
    for (const std::string& name : contours->keys()) desc.contours[name] = parse_contour(contours->required(name));
  if (auto eyes = root.optional("eyes"))
    for (const std::string& name : eyes->keys()) desc.eyes[name] = parse_cornea(eyes->required(name));
  if (auto f = root.optional("corrective_vertices")) desc.corrective_vertices = f->as_nonnegative_int_array();
  if (auto f = root.optional("fixed_vertices")) desc.fixed_vertices = f->as_nonnegative_int_array();
  if (auto regions = root.optional("regions"))
    for (const std::string& name : regions->keys())
      desc.regions[name] = regions->required(name).as_nonnegative_int_array();

  check_description(desc, path_for_errors);
  return desc;
}

RigDescription read_rig_description(const std::string& path) {
  return parse_rig_description(read_file(path), path);
}

void validate_rig_description(const RigDescription& desc, const BlendshapeRig& rig,
                              const std::string& path_for_errors) {
  const std::string& file = path_for_errors;
  check_description(desc, file);
  const int vertex_count = rig.vertex_count();
  const bool has_faces = rig.triangles.rows() > 0;
  const MeshLookup mesh(has_faces ? rig.triangles : Triangles());

  for (const auto& [name, bound] : desc.shape_bounds)
    if (rig.find_shape(name) < 0)
      throw InputError(file, member_path("weight_bounds", name),
                       "expected the name of one of the rig's " + std::to_string(rig.shape_count()) +
                           " shapes (unknown shape \"" + name + "\")");

  for (size_t i = 0; i < desc.markers.size(); ++i) {
    const MarkerPoint& m = desc.markers[i];
    const std::string path = member_path(element_path("markers", i), "vertices");
    check_below({m.vertices.begin(), m.vertices.end()}, vertex_count, file, path);
    if (has_faces && !mesh.has_triangle(m.vertices))
      throw InputError(file, path,
                       "expected the vertices of one mesh triangle, got " + std::to_string(m.vertices[0]) + ", " +
                           std::to_string(m.vertices[1]) + ", " + std::to_string(m.vertices[2]));
  }

  for (const auto& [name, contour] : desc.contours) {
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      const std::vector<int>& chain = contour.candidates[c].vertices;
      const std::string path = member_path(candidate_path(name, c), "vertices");
      check_below(chain, vertex_count, file, path);
      if (!has_faces) continue;
      for (size_t k = 1; k < chain.size(); ++k)
        if (!mesh.has_edge(chain[k - 1], chain[k]))
          throw InputError(file, element_path(path, k),
                           "expected a mesh edge from vertex " + std::to_string(chain[k - 1]) + " to vertex " +
                               std::to_string(chain[k]) + " (a candidate follows mesh edges)");
    }
  }

  if (desc.corrective_vertices) check_below(*desc.corrective_vertices, vertex_count, file, "corrective_vertices");
  check_below(desc.fixed_vertices, vertex_count, file, "fixed_vertices");
  for (const auto& [name, vertices] : desc.regions)
    check_below(vertices, vertex_count, file, member_path("regions", name));
}

std::string format_rig_description(const RigDescription& desc) {
  check_description(desc, "(rig description being written)");
  nlohmann::ordered_json doc = json::document_header(kFormat, kVersion);
  doc["mesh"] = desc.mesh;
  if (!desc.mesh_name.empty()) doc["mesh_name"] = desc.mesh_name;
  doc["unit_m"] = desc.unit_m;

  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  bounds["default"] = bound_json(desc.default_bounds);
  for (const auto& [name, b] : desc.shape_bounds) bounds[name] = bound_json(b);
  doc["weight_bounds"] = bounds;

  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  for (const MarkerPoint& m : desc.markers) {
    nlohmann::ordered_json jm = nlohmann::ordered_json::object();
    jm["name"] = m.name;
    jm["vertices"] = m.vertices;
    jm["weights"] = m.weights;
    markers.push_back(jm);
  }
  doc["markers"] = markers;

  nlohmann::ordered_json contours = nlohmann::ordered_json::object();
  for (const char* name : kContourNames) {  // the formats' order
    auto it = desc.contours.find(name);
    if (it == desc.contours.end()) continue;
    nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
    for (const ContourCandidate& c : it->second.candidates) {
      nlohmann::ordered_json jc = nlohmann::ordered_json::object();
      jc["vertices"] = c.vertices;
      if (c.middle >= 0) jc["middle"] = c.middle;
      candidates.push_back(jc);
    }
    nlohmann::ordered_json jcontour = nlohmann::ordered_json::object();
    jcontour["candidates"] = candidates;
    if (!it->second.eye.empty()) jcontour["eye"] = it->second.eye;
    contours[name] = jcontour;
  }
  doc["contours"] = contours;

  nlohmann::ordered_json eyes = nlohmann::ordered_json::object();
  for (const auto& [name, cornea] : desc.eyes) {
    nlohmann::ordered_json je = nlohmann::ordered_json::object();
    je["cornea_center"] = {cornea.center.x(), cornea.center.y(), cornea.center.z()};
    je["cornea_radius"] = cornea.radius;
    eyes[name] = je;
  }
  doc["eyes"] = eyes;

  if (desc.corrective_vertices) doc["corrective_vertices"] = *desc.corrective_vertices;
  doc["fixed_vertices"] = desc.fixed_vertices;
  nlohmann::ordered_json regions = nlohmann::ordered_json::object();
  for (const auto& [name, vertices] : desc.regions) regions[name] = vertices;
  doc["regions"] = regions;
  return json::format_json(doc);
}

void write_rig_description(const RigDescription& desc, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_rig_description(desc); }));
}

}  // namespace oris::importer
