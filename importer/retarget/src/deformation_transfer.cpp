#include "oris/importer/retarget/deformation_transfer.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

constexpr const char* kSource = "deformation transfer";

// Sumner-Popovic's frame of one triangle: its two edges and the normal scaled by 1 / sqrt(|e1 x e2|),
// as columns (3 x 3). The scaling makes the normal's length follow the triangle's size.
Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d cross = e1.cross(e2);
  const double length = cross.norm();
  Eigen::Matrix3d frame;
  frame.col(0) = e1;
  frame.col(1) = e2;
  frame.col(2) = length > 0.0 ? Eigen::Vector3d(cross / std::sqrt(length)) : Eigen::Vector3d::Zero();
  return frame;
}

// True when the triangle has a usable area: twice its area above 1e-12 of its squared edge lengths.
bool is_proper_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double scale = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  const double twice_area = (b - a).cross(c - a).norm();
  return std::isfinite(twice_area) && twice_area > 1e-12 * scale;
}

// Union-find over vertices, for the connected components of the usable triangles.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int v) {
    while (parent[static_cast<size_t>(v)] != v) {
      parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
      v = parent[static_cast<size_t>(v)];
    }
    return v;
  }
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);  // the root is the smallest
  }
};

}  // namespace

void require_shared_topology(int actor_vertex_count, const Triangles& actor_triangles, const std::string& actor_file,
                             int creature_vertex_count, const Triangles& creature_triangles,
                             const std::string& creature_file) {
  const std::string both = " (actor " + actor_file + ", creature " + creature_file + ")";
  if (creature_vertex_count != actor_vertex_count)
    throw InputError(creature_file, "neutral",
                     "expected the actor's topology: " + std::to_string(actor_vertex_count) + " vertices like " +
                         actor_file + ", got " + std::to_string(creature_vertex_count) + both);
  if (creature_triangles.rows() != actor_triangles.rows())
    throw InputError(creature_file, "triangles",
                     "expected the actor's topology: " + std::to_string(actor_triangles.rows()) + " triangles like " +
                         actor_file + ", got " + std::to_string(creature_triangles.rows()) + both);
  for (Eigen::Index t = 0; t < actor_triangles.rows(); ++t)
    if (creature_triangles.row(t) != actor_triangles.row(t))
      throw InputError(creature_file, "triangles[" + std::to_string(t) + "]",
                       "expected the actor's topology: triangle (" + std::to_string(actor_triangles(t, 0)) + ", " +
                           std::to_string(actor_triangles(t, 1)) + ", " + std::to_string(actor_triangles(t, 2)) +
                           ") like " + actor_file + ", got (" + std::to_string(creature_triangles(t, 0)) + ", " +
                           std::to_string(creature_triangles(t, 1)) + ", " + std::to_string(creature_triangles(t, 2)) +
                           ")" + both);
}

void require_shared_topology(const BlendshapeRig& actor, const std::string& actor_file, const BlendshapeRig& creature,
                             const std::string& creature_file) {
  require_shared_topology(actor.vertex_count(), actor.triangles, actor_file, creature.vertex_count(),
                          creature.triangles, creature_file);
}

struct DeformationTransfer::Impl {
  // One triangle that carries energy (proper in both neutrals).
  struct Face {
    std::array<int, 3> vertex{};
    double area = 0.0;                    // of the creature neutral's triangle, rig units^2
    Eigen::Matrix3d gradient;             // D_j = B pinv(E_j(C0)): row k = local vertex k, columns x, y, z
    Eigen::Matrix3d actor_frame_inverse;  // [e1 e2 n]^-1 of the actor neutral
  };
  Vertices actor_neutral, creature_neutral;  // #V x 3
  std::vector<Face> faces;
  std::vector<int> anchors;                                   // ascending
  std::vector<int> free_vertices;                             // ascending: the unknowns
  Eigen::SparseMatrix<double> free_anchor;                    // #free x #anchors block of L
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor;  // of the #free x #free block of L
};

DeformationTransfer::DeformationTransfer(const Vertices& actor_neutral, const Vertices& creature_neutral,
                                         const Triangles& triangles, std::span<const int> anchors)
    : impl_(std::make_unique<Impl>()) {
  const int vertex_count = static_cast<int>(actor_neutral.rows());
  if (creature_neutral.rows() != actor_neutral.rows())
    throw InputError(kSource, "creature neutral",
                     "expected " + std::to_string(vertex_count) + " vertices like the actor neutral, got " +
                         std::to_string(creature_neutral.rows()));
  if (!actor_neutral.allFinite() || !creature_neutral.allFinite())
    throw InputError(kSource, "neutral", "expected finite neutral positions");
  if (triangles.rows() > 0 && (triangles.minCoeff() < 0 || triangles.maxCoeff() >= vertex_count))
    throw InputError(kSource, "triangles", "expected vertex indices in [0, " + std::to_string(vertex_count) + ")");
  Impl& m = *impl_;
  m.actor_neutral = actor_neutral;
  m.creature_neutral = creature_neutral;

  // The triangles' gradient operators on the creature neutral and the actor's rest frames.
  DisjointSets components(vertex_count);
  std::vector<char> reached(static_cast<size_t>(vertex_count), 0);
  const Eigen::Matrix<double, 3, 2> edge_of_vertices{{-1.0, -1.0}, {1.0, 0.0}, {0.0, 1.0}};  // E = X^T B
  m.faces.reserve(static_cast<size_t>(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const int i = triangles(t, 0), j = triangles(t, 1), k = triangles(t, 2);
    const Eigen::Vector3d c1 = creature_neutral.row(i), c2 = creature_neutral.row(j), c3 = creature_neutral.row(k);
    const Eigen::Vector3d a1 = actor_neutral.row(i), a2 = actor_neutral.row(j), a3 = actor_neutral.row(k);
    if (!is_proper_triangle(c1, c2, c3) || !is_proper_triangle(a1, a2, a3)) continue;  // no energy
    Eigen::Matrix<double, 3, 2> edges;
    edges.col(0) = c2 - c1;
    edges.col(1) = c3 - c1;
    const Eigen::Matrix2d gram = edges.transpose() * edges;
    const Eigen::Matrix<double, 2, 3> pseudo_inverse = gram.inverse() * edges.transpose();
    const double area = 0.5 * edges.col(0).cross(edges.col(1)).norm();
    Impl::Face face;
    face.vertex = {i, j, k};
    face.area = area;
    face.gradient = edge_of_vertices * pseudo_inverse;
    face.actor_frame_inverse = triangle_frame(a1, a2, a3).inverse();
    m.faces.push_back(face);
    components.join(i, j);
    components.join(i, k);
    for (int v : face.vertex) reached[static_cast<size_t>(v)] = 1;
  }

  // Anchors: the given ones, every unreached vertex, and one per component still without an anchor.
  std::vector<char> is_anchor(static_cast<size_t>(vertex_count), 0);
  for (size_t a = 0; a < anchors.size(); ++a) {
    const int v = anchors[a];
    if (v < 0 || v >= vertex_count)
      throw InputError(
          kSource, "anchors[" + std::to_string(a) + "]",
          "expected a vertex index in [0, " + std::to_string(vertex_count) + "), got " + std::to_string(v));
    is_anchor[static_cast<size_t>(v)] = 1;
  }
  std::vector<char> component_anchored(static_cast<size_t>(vertex_count), 0);
  for (int v = 0; v < vertex_count; ++v) {
    if (!reached[static_cast<size_t>(v)]) is_anchor[static_cast<size_t>(v)] = 1;
    if (is_anchor[static_cast<size_t>(v)]) component_anchored[static_cast<size_t>(components.find(v))] = 1;
  }
  for (int v = 0; v < vertex_count; ++v) {  // ascending: the component's root is its smallest vertex
    const int root = components.find(v);
    if (!component_anchored[static_cast<size_t>(root)]) {
      is_anchor[static_cast<size_t>(v)] = 1;
      component_anchored[static_cast<size_t>(root)] = 1;
    }
  }
  std::vector<int> column(static_cast<size_t>(vertex_count));  // vertex -> index among free or anchors
  for (int v = 0; v < vertex_count; ++v) {
    std::vector<int>& list = is_anchor[static_cast<size_t>(v)] ? m.anchors : m.free_vertices;
    column[static_cast<size_t>(v)] = static_cast<int>(list.size());
    list.push_back(v);
  }

  // L = sum_j area_j D_j D_j^T, split into its free-free and free-anchor blocks.
  std::vector<Eigen::Triplet<double>> free_free, free_anchor;
  free_free.reserve(m.faces.size() * 9);
  for (const Impl::Face& face : m.faces) {
    const Eigen::Matrix3d block = face.area * (face.gradient * face.gradient.transpose());
    for (int r = 0; r < 3; ++r) {
      const int vr = face.vertex[static_cast<size_t>(r)];
      if (is_anchor[static_cast<size_t>(vr)]) continue;
      for (int c = 0; c < 3; ++c) {
        const int vc = face.vertex[static_cast<size_t>(c)];
        const double value = block(r, c);
        auto& target = is_anchor[static_cast<size_t>(vc)] ? free_anchor : free_free;
        target.emplace_back(column[static_cast<size_t>(vr)], column[static_cast<size_t>(vc)], value);
      }
    }
  }
  const auto free_count = static_cast<Eigen::Index>(m.free_vertices.size());
  const auto anchor_count = static_cast<Eigen::Index>(m.anchors.size());
  Eigen::SparseMatrix<double> system(free_count, free_count);
  system.setFromTriplets(free_free.begin(), free_free.end());
  m.free_anchor.resize(free_count, anchor_count);
  m.free_anchor.setFromTriplets(free_anchor.begin(), free_anchor.end());
  m.free_anchor.makeCompressed();
  if (free_count > 0) {
    m.factor.compute(system);
    if (m.factor.info() != Eigen::Success)
      throw InputError(kSource, "neutral", "expected a creature neutral whose deformation-transfer system factors");
  }
}

DeformationTransfer::~DeformationTransfer() = default;
DeformationTransfer::DeformationTransfer(DeformationTransfer&&) noexcept = default;
DeformationTransfer& DeformationTransfer::operator=(DeformationTransfer&&) noexcept = default;

int DeformationTransfer::vertex_count() const { return static_cast<int>(impl_->actor_neutral.rows()); }
const std::vector<int>& DeformationTransfer::anchors() const { return impl_->anchors; }

Vertices DeformationTransfer::transfer(const Vertices& actor_pose) const {
  const Impl& m = *impl_;
  if (actor_pose.rows() != m.actor_neutral.rows())
    throw InputError(kSource, "actor pose",
                     "expected " + std::to_string(m.actor_neutral.rows()) + " vertices like the actor neutral, got " +
                         std::to_string(actor_pose.rows()));

  // Right-hand side: sum_j area_j D_j S_j^T, scattered to the triangles' vertices (#V x 3).
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(actor_pose.rows(), 3);
  for (const Impl::Face& face : m.faces) {
    const Eigen::Vector3d p1 = actor_pose.row(face.vertex[0]), p2 = actor_pose.row(face.vertex[1]),
                          p3 = actor_pose.row(face.vertex[2]);
    const Eigen::Matrix3d gradient = triangle_frame(p1, p2, p3) * face.actor_frame_inverse;  // S_j
    const Eigen::Matrix3d contribution = face.area * (face.gradient * gradient.transpose());
    for (int k = 0; k < 3; ++k) rhs.row(face.vertex[static_cast<size_t>(k)]) += contribution.row(k);
  }

  Vertices out(actor_pose.rows(), 3);
  Eigen::MatrixXd held(static_cast<Eigen::Index>(m.anchors.size()), 3);  // anchors: C0 + actor displacement
  for (size_t a = 0; a < m.anchors.size(); ++a) {
    const int v = m.anchors[a];
    held.row(static_cast<Eigen::Index>(a)) = m.creature_neutral.row(v) + (actor_pose.row(v) - m.actor_neutral.row(v));
    out.row(v) = held.row(static_cast<Eigen::Index>(a));
  }
  if (m.free_vertices.empty()) return out;
  Eigen::MatrixXd free_rhs(static_cast<Eigen::Index>(m.free_vertices.size()), 3);
  for (size_t f = 0; f < m.free_vertices.size(); ++f)
    free_rhs.row(static_cast<Eigen::Index>(f)) = rhs.row(m.free_vertices[f]);
  free_rhs -= m.free_anchor * held;
  const Eigen::MatrixXd solved = m.factor.solve(free_rhs);
  for (size_t f = 0; f < m.free_vertices.size(); ++f)
    out.row(m.free_vertices[f]) = solved.row(static_cast<Eigen::Index>(f));
  return out;
}

Vertices DeformationTransfer::transfer_delta(const Vertices& actor_delta) const {
  const Impl& m = *impl_;
  if (actor_delta.rows() != m.actor_neutral.rows())
    throw InputError(kSource, "actor delta",
                     "expected " + std::to_string(m.actor_neutral.rows()) + " vertices like the actor neutral, got " +
                         std::to_string(actor_delta.rows()));
  Vertices delta = transfer(m.actor_neutral + actor_delta) - m.creature_neutral;
  return delta;
}

BlendshapeRig transfer_blendshapes(const BlendshapeRig& actor, const Vertices& creature_neutral,
                                   std::span<const int> anchors,
                                   const std::function<void(int done, int total)>& on_shape) {
  const DeformationTransfer transfer(actor.neutral, creature_neutral, actor.triangles, anchors);
  BlendshapeRig creature;
  creature.neutral = creature_neutral;
  creature.triangles = actor.triangles;
  creature.shape_names = actor.shape_names;
  creature.unit_m = actor.unit_m;
  creature.deltas.reserve(actor.deltas.size());
  for (size_t s = 0; s < actor.deltas.size(); ++s) {
    creature.deltas.push_back(transfer.transfer_delta(actor.deltas[s]));
    if (on_shape) on_shape(static_cast<int>(s) + 1, static_cast<int>(actor.deltas.size()));
  }
  return creature;
}

}  // namespace oris::importer
