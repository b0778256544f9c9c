// RigDescription: the `oris.rig` JSON (spec/formats.md), what the solver knows about a rig beyond its
// mesh: marker skin points, candidate edge-contours, corneas, the corrective's vertices, the fixed
// border and report regions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace oris::importer {

// A painted dot: the barycentric point sum_k weights[k] * V[vertices[k]] on one triangle.
struct MarkerPoint {
  std::string name;                // unique
  std::array<int, 3> vertices{};   // vertex indices of one mesh triangle
  std::array<double, 3> weights{}; // barycentric weights, each in [0, 1], summing to 1
};

// One candidate edge-contour: a vertex chain along mesh edges, ordered from s = 0 to s = 1.
struct ContourCandidate {
  std::vector<int> vertices;  // at least 2
  int middle = -1;            // index into `vertices` of the s = 0.5 vertex, -1 when absent
};

struct Contour {
  std::vector<ContourCandidate> candidates;  // at least 1
  std::string eye;                           // "L" or "R" for lids, empty for lips
};

// A cornea, rigid in rig space: eyelids slide on it.
struct Cornea {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // rig units
  double radius = 0.0;                               // rig units, > 0
};

// The six contour names the formats allow.
inline const std::array<const char*, 6> kContourNames = {"lip_upper", "lip_lower", "lid_upper_L",
                                                         "lid_lower_L", "lid_upper_R", "lid_lower_R"};

struct RigDescription {
  std::string mesh;       // glTF path, relative to the rig description file
  std::string mesh_name;  // empty: the file's only (or first) mesh
  double unit_m = 1.0;    // metres per rig unit

  std::pair<double, double> default_bounds{-1.0, 1.0};                // applies to every shape not named
  std::map<std::string, std::pair<double, double>> shape_bounds;     // per shape name, lo <= hi

  std::vector<MarkerPoint> markers;
  std::map<std::string, Contour> contours;  // keys from kContourNames
  std::map<std::string, Cornea> eyes;       // keys "L", "R"
  std::optional<std::vector<int>> corrective_vertices;  // absent: all vertices
  std::vector<int> fixed_vertices;
  std::map<std::string, std::vector<int>> regions;  // "face", "mouth", "eyes", ...

  // Bounds of the shape called `name`.
  std::pair<double, double> bounds_of(const std::string& name) const {
    auto it = shape_bounds.find(name);
    return it == shape_bounds.end() ? default_bounds : it->second;
  }
};

}  // namespace oris::importer
