#include "oris/importer/solve/point_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

PointConstraint pixel_constraint(const std::array<int, 3>& vertices, const std::array<double, 3>& weights,
                                 const Eigen::Vector2d& pixel, const Projection& projection, double omega) {
  PointConstraint c;
  c.vertices = vertices;
  c.weights = weights;
  c.target = PointTarget::pixel;
  c.pixel = pixel;
  c.projection = projection;
  c.omega = omega;
  return c;
}

PointConstraint point_constraint(const std::array<int, 3>& vertices, const std::array<double, 3>& weights,
                                 const Eigen::Vector3d& point, double omega) {
  PointConstraint c;
  c.vertices = vertices;
  c.weights = weights;
  c.target = PointTarget::point3d;
  c.point = point;
  c.omega = omega;
  return c;
}

int row_count(const std::vector<PointConstraint>& constraints) {
  int rows = 0;
  for (const PointConstraint& c : constraints) rows += row_count(c);
  return rows;
}

Eigen::Vector3d skin_point(const Vertices& vertices, const PointConstraint& c) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (c.weights[static_cast<size_t>(k)] != 0.0)
      x += c.weights[static_cast<size_t>(k)] * vertices.row(c.vertices[static_cast<size_t>(k)]).transpose();
  return x;
}

namespace {

double row_scale(const PointConstraint& c) {
  const double s = std::sqrt(std::max(c.omega, 0.0));
  return c.target == PointTarget::pixel ? s * c.inverse_depth : s;
}

}  // namespace

ConstraintRows constraint_rows(const PointConstraint& c) {
  ConstraintRows r;
  if (c.target == PointTarget::pixel) {
    const Projection& P = c.projection;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Matrix<double, 1, 4> row = c.pixel[i] * P.row(2) - P.row(i);  // eq. 1
      r.a.row(i) = row.head<3>();
      r.c[i] = row[3];
    }
    r.rows = 2;
  } else {
    r.a = Eigen::Matrix3d::Identity();  // eq. 2: x - p
    r.c = -c.point;
    r.rows = 3;
  }
  const double s = row_scale(c);
  r.a *= s;
  r.c *= s;
  return r;
}

Eigen::VectorXd algebraic_residuals(const std::vector<PointConstraint>& constraints, const Vertices& vertices) {
  Eigen::VectorXd r(row_count(constraints));
  Eigen::Index row = 0;
  for (const PointConstraint& c : constraints) {
    const ConstraintRows cr = constraint_rows(c);
    const Eigen::Vector3d value = cr.a * skin_point(vertices, c) + cr.c;
    r.segment(row, cr.rows) = value.head(cr.rows);
    row += cr.rows;
  }
  return r;
}

Eigen::VectorXd constraint_errors(const std::vector<PointConstraint>& constraints, const Vertices& vertices) {
  Eigen::VectorXd e(static_cast<Eigen::Index>(constraints.size()));
  for (size_t i = 0; i < constraints.size(); ++i) {
    const PointConstraint& c = constraints[i];
    const Eigen::Vector3d x = skin_point(vertices, c);
    if (c.target == PointTarget::pixel) {
      const Eigen::Vector3d h = c.projection.leftCols<3>() * x + c.projection.col(3);
      e[static_cast<Eigen::Index>(i)] =
          h.z() > 0.0 ? (h.head<2>() / h.z() - c.pixel).norm() : std::numeric_limits<double>::infinity();
    } else {
      e[static_cast<Eigen::Index>(i)] = (x - c.point).norm();
    }
  }
  return e;
}

namespace {

void set_inverse_depth(PointConstraint& c, const Eigen::Vector3d& x) {
  if (c.target != PointTarget::pixel) return;
  const double w = c.projection.row(2).head<3>().dot(x) + c.projection(2, 3);
  if (w > 0.0) c.inverse_depth = 1.0 / w;
}

}  // namespace

void set_inverse_depths(std::vector<PointConstraint>& constraints, const Vertices& reference) {
  for (PointConstraint& c : constraints) set_inverse_depth(c, skin_point(reference, c));
}

void set_inverse_depths(std::vector<PointConstraint>& constraints, const GatheredShapes& gathered,
                        const Eigen::VectorXd& subset_weights) {
  for (PointConstraint& c : constraints)
    if (c.target == PointTarget::pixel) set_inverse_depth(c, gathered.point_at(c, subset_weights));
}

std::vector<PointConstraint> frame_point_constraints(const Capture& capture, const CaptureFrame& frame,
                                                     const RigDescription& desc, double omega_markers,
                                                     double omega_bundles, const std::string& file) {
  std::map<std::string, const MarkerPoint*> marker_of;
  for (const MarkerPoint& m : desc.markers) marker_of[m.name] = &m;
  const std::string where = "frame " + std::to_string(frame.frame);
  auto find_marker = [&](const std::string& name, const std::string& path) -> const MarkerPoint& {
    auto it = marker_of.find(name);
    if (it == marker_of.end())
      throw InputError(file, path, "expected a marker of the rig description, got \"" + name + "\"");
    return *it->second;
  };
  std::vector<PointConstraint> constraints;
  if (omega_markers > 0.0) {
    for (const auto& [camera_name, observed] : frame.markers) {
      const int camera = capture.find_camera(camera_name);
      if (camera < 0)
        throw InputError(file, where + ".markers." + camera_name, "expected a camera of the capture");
      const Projection& P = capture.cameras[static_cast<size_t>(camera)].projection;
      for (const auto& [marker_name, pixel] : observed) {
        const MarkerPoint& m = find_marker(marker_name, where + ".markers." + camera_name + "." + marker_name);
        constraints.push_back(pixel_constraint(m.vertices, m.weights, pixel, P, omega_markers));
      }
    }
  }
  if (omega_bundles > 0.0) {
    for (const auto& [marker_name, point] : frame.bundles) {
      const MarkerPoint& m = find_marker(marker_name, where + ".bundles." + marker_name);
      constraints.push_back(point_constraint(m.vertices, m.weights, point, omega_bundles));
    }
  }
  return constraints;
}

std::vector<int> constrainable_vertices(const RigDescription& desc) {
  std::vector<int> v;
  for (const MarkerPoint& m : desc.markers) v.insert(v.end(), m.vertices.begin(), m.vertices.end());
  for (const auto& [name, contour] : desc.contours)
    for (const ContourCandidate& candidate : contour.candidates)
      v.insert(v.end(), candidate.vertices.begin(), candidate.vertices.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

GatheredShapes::GatheredShapes(const BlendshapeRig& rig, std::vector<int> shapes, const std::vector<int>& vertices)
    : shapes_(std::move(shapes)), local_(static_cast<size_t>(rig.vertex_count()), -1) {
  for (int s : shapes_)
    if (s < 0 || s >= rig.shape_count()) throw std::out_of_range("GatheredShapes: shape index outside the rig");
  std::vector<int> gathered;
  for (int v : vertices) {
    if (v < 0 || v >= rig.vertex_count()) throw std::out_of_range("GatheredShapes: vertex index outside the rig");
    if (local_[static_cast<size_t>(v)] >= 0) continue;
    local_[static_cast<size_t>(v)] = static_cast<int>(gathered.size());
    gathered.push_back(v);
  }
  const Eigen::Index g = static_cast<Eigen::Index>(gathered.size());
  neutral_.resize(g, 3);
  deltas_.resize(3 * g, static_cast<Eigen::Index>(shapes_.size()));
  for (Eigen::Index l = 0; l < g; ++l) {
    const int v = gathered[static_cast<size_t>(l)];
    neutral_.row(l) = rig.neutral.row(v);
    for (size_t j = 0; j < shapes_.size(); ++j)
      deltas_.block<3, 1>(3 * l, static_cast<Eigen::Index>(j)) =
          rig.deltas[static_cast<size_t>(shapes_[j])].row(v).transpose();
  }
}

int GatheredShapes::local_row(int v) const {
  if (!has_vertex(v)) throw std::out_of_range("GatheredShapes: vertex " + std::to_string(v) + " was not gathered");
  return local_[static_cast<size_t>(v)];
}

void GatheredShapes::point_basis(const PointConstraint& c, Eigen::Vector3d& x0,
                                 Eigen::Matrix<double, 3, Eigen::Dynamic>& X) const {
  x0.setZero();
  X.setZero(3, shape_count());
  for (size_t k = 0; k < 3; ++k) {
    const double b = c.weights[k];
    if (b == 0.0) continue;
    const int l = local_row(c.vertices[k]);
    x0 += b * neutral_.row(l).transpose();
    X += b * deltas_.middleRows<3>(3 * static_cast<Eigen::Index>(l));
  }
}

Eigen::Vector3d GatheredShapes::point_at(const PointConstraint& c, const Eigen::VectorXd& subset_weights) const {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < 3; ++k) {
    const double b = c.weights[k];
    if (b == 0.0) continue;
    const int l = local_row(c.vertices[k]);
    x += b * (neutral_.row(l).transpose() + deltas_.middleRows<3>(3 * static_cast<Eigen::Index>(l)) * subset_weights);
  }
  return x;
}

LinearRows linear_rows(const std::vector<PointConstraint>& constraints, const GatheredShapes& gathered) {
  LinearRows out;
  out.A.resize(row_count(constraints), gathered.shape_count());
  out.b.resize(out.A.rows());
  Eigen::Vector3d x0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> X(3, gathered.shape_count());
  Eigen::Index row = 0;
  for (const PointConstraint& c : constraints) {
    gathered.point_basis(c, x0, X);
    const ConstraintRows cr = constraint_rows(c);
    // residual = a (x0 + X w) + c  =>  A = a X, b = -(a x0 + c)
    out.A.middleRows(row, cr.rows).noalias() = cr.a.topRows(cr.rows) * X;
    out.b.segment(row, cr.rows) = -(cr.a.topRows(cr.rows) * x0 + cr.c.head(cr.rows));
    row += cr.rows;
  }
  return out;
}

}  // namespace oris::importer
