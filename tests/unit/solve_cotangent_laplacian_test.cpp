// The cotangent Laplacian: linear precision on planar meshes, zero row sums, symmetry, negative
// semi-definiteness, and the hand-computed values of two equilateral triangles.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <random>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/cotangent_laplacian.h"

using namespace oris::importer;

namespace {

using oris::importer::Triangles;
using oris::importer::Vertices;

// An n x n grid in a tilted plane, interior vertices jittered (many obtuse triangles), diagonals alternating.
void jittered_plane(int n, Vertices& v, Triangles& f, std::vector<char>& interior) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const Eigen::Vector3d origin(0.2, -1.0, 3.0), du = Eigen::Vector3d(1.0, 0.5, 0.2).normalized();
  const Eigen::Vector3d dv = du.cross(Eigen::Vector3d(0.1, 0.3, 1.0)).normalized();
  v.resize(n * n, 3);
  interior.assign(static_cast<size_t>(n * n), 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const bool inside = i > 0 && j > 0 && i < n - 1 && j < n - 1;
      const double x = i + (inside ? jitter(rng) : 0.0), y = j + (inside ? jitter(rng) : 0.0);
      v.row(i * n + j) = (origin + x * du + y * dv).transpose();
      interior[static_cast<size_t>(i * n + j)] = inside;
    }
  f.resize(2 * (n - 1) * (n - 1), 3);
  int t = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + n, c = b + 1, d = a + 1;
      if ((i + j) % 2) {
        f.row(t++) << a, b, c;
        f.row(t++) << a, c, d;
      } else {
        f.row(t++) << a, b, d;
        f.row(t++) << b, c, d;
      }
    }
}

// Icosahedron subdivided `levels` times onto the unit sphere.
void sphere(int levels, Vertices& v, Triangles& f) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> pts = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                      {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<std::array<int, 3>> tris = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                          {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& q : pts) q.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[static_cast<size_t>(a)] + pts[static_cast<size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (auto [a, b, c] : tris) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris = next;
  }
  v.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  f.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) f.row(static_cast<Eigen::Index>(i)) << tris[i][0], tris[i][1], tris[i][2];
}

void expect_symmetric_zero_rows(const Eigen::SparseMatrix<double>& l) {
  const Eigen::MatrixXd d(l);
  const double scale = d.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 0.0);
  EXPECT_LE((d - d.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
  EXPECT_LE(d.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale);
}

TEST(SolveCotangentLaplacian, LinearFieldIsHarmonicOnAnIrregularPlanarMesh) {
  Vertices v;
  Triangles f;
  std::vector<char> interior;
  jittered_plane(12, v, f, interior);
  const Eigen::SparseMatrix<double> l = oris::importer::cotangent_laplacian(v, f);
  // Some triangles really are obtuse (negative cotangents kept).
  int obtuse = 0;
  for (Eigen::Index t = 0; t < f.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = v.row(f(t, k)), a = v.row(f(t, (k + 1) % 3)), b = v.row(f(t, (k + 2) % 3));
      obtuse += (a - p).dot(b - p) < 0.0;
    }
  EXPECT_GT(obtuse, 5);
  const Eigen::Vector3d gradient(0.7, -1.3, 2.1);
  const Eigen::VectorXd field = (v * gradient).array() + 4.0;  // linear in position
  const Eigen::VectorXd lf = l * field;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    if (interior[static_cast<size_t>(i)]) {
      EXPECT_NEAR(lf[i], 0.0, 1e-10) << "vertex " << i;
    }
  // Each coordinate is itself a linear field.
  const Eigen::MatrixXd lv = l * Eigen::MatrixXd(v);
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    if (interior[static_cast<size_t>(i)]) {
      EXPECT_LE(lv.row(i).norm(), 1e-10);
    }
  expect_symmetric_zero_rows(l);
}

TEST(SolveCotangentLaplacian, ConstantIsHarmonicOnASpherePatchAndTheMatrixIsNegativeSemiDefinite) {
  Vertices v;
  Triangles f;
  sphere(3, v, f);
  std::vector<int> patch;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    if (v(i, 2) > 0.3) patch.push_back(static_cast<int>(i));
  const Eigen::SparseMatrix<double> l = oris::importer::cotangent_laplacian(v, f, patch);
  ASSERT_EQ(l.rows(), static_cast<Eigen::Index>(patch.size()));
  const Eigen::VectorXd lc = l * Eigen::VectorXd::Constant(l.cols(), 2.5);
  EXPECT_LE(lc.cwiseAbs().maxCoeff(), 1e-10);
  expect_symmetric_zero_rows(l);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen{Eigen::MatrixXd(l)};
  EXPECT_LE(eigen.eigenvalues().maxCoeff(), 1e-10);
  EXPECT_LT(eigen.eigenvalues().minCoeff(), -1e-3);
  // Exactly one zero eigenvalue: the patch is connected.
  EXPECT_LT(eigen.eigenvalues()(eigen.eigenvalues().size() - 2), -1e-6);
}

TEST(SolveCotangentLaplacian, ProceduralFaceIsSymmetricWithZeroRowsAndNegativeSemiDefinite) {
  const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
  const oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
  ASSERT_TRUE(desc.corrective_vertices.has_value());
  const Eigen::SparseMatrix<double> l = oris::importer::cotangent_laplacian(rig.neutral, rig.triangles, *desc.corrective_vertices);
  ASSERT_EQ(l.rows(), static_cast<Eigen::Index>(desc.corrective_vertices->size()));
  const Eigen::SparseMatrix<double> asym = l - Eigen::SparseMatrix<double>(l.transpose());
  EXPECT_LE(asym.coeffs().cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd sums = l * Eigen::VectorXd::Ones(l.cols());
  EXPECT_LE(sums.cwiseAbs().maxCoeff(), 1e-9);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x(l.cols());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = normal(rng);
    EXPECT_LE(x.dot(l * x), 0.0);
  }
  // A non-planar mesh: constants are still in the null space, and x^T L x = -sum of edge weights x diffs^2.
  EXPECT_LT(l.diagonal().maxCoeff(), 0.0);
}

TEST(SolveCotangentLaplacian, TwoEquilateralTrianglesMatchTheHandComputedValues) {
  // Unit equilateral triangles (0, 1, 2) and (1, 3, 2) sharing edge 1-2; every angle is 60 deg, cot = 1/sqrt(3).
  Vertices v(4, 3);
  const double h = std::sqrt(3.0) / 2.0;
  v << 0, 0, 0, 1, 0, 0, 0.5, h, 0, 1.5, h, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 1, 3, 2;
  const Eigen::MatrixXd l(oris::importer::cotangent_laplacian(v, f));
  const double c = 1.0 / std::sqrt(3.0);
  EXPECT_NEAR(l(1, 2), c, 1e-14);        // shared edge: (cot + cot) / 2
  EXPECT_NEAR(l(0, 1), c / 2, 1e-14);    // border edges: cot / 2
  EXPECT_NEAR(l(0, 2), c / 2, 1e-14);
  EXPECT_NEAR(l(3, 1), c / 2, 1e-14);
  EXPECT_NEAR(l(3, 2), c / 2, 1e-14);
  EXPECT_EQ(l(0, 3), 0.0);               // not an edge
  EXPECT_NEAR(l(0, 0), -c, 1e-14);
  EXPECT_NEAR(l(3, 3), -c, 1e-14);
  EXPECT_NEAR(l(1, 1), -2 * c, 1e-14);
  EXPECT_NEAR(l(2, 2), -2 * c, 1e-14);
}

TEST(SolveCotangentLaplacian, SubsetKeepsOnlyItsTrianglesAndDegenerateTrianglesAddNothing) {
  Vertices v(5, 3);
  const double h = std::sqrt(3.0) / 2.0;
  v << 0, 0, 0, 1, 0, 0, 0.5, h, 0, 1.5, h, 0, 2.0, 0, 0;
  Triangles f(3, 3);
  f << 0, 1, 2, 1, 3, 2, 1, 4, 1;  // the last one is degenerate (a repeated vertex)
  const Eigen::MatrixXd full(oris::importer::cotangent_laplacian(v, f));
  EXPECT_TRUE(full.allFinite());
  EXPECT_EQ(full.row(4).cwiseAbs().sum(), 0.0);
  // Only triangle (0, 1, 2) lies inside {2, 0, 1}: rows/columns in the order given.
  const Eigen::MatrixXd sub(oris::importer::cotangent_laplacian(v, f, {2, 0, 1}));
  const double c = 1.0 / std::sqrt(3.0);
  EXPECT_NEAR(sub(0, 1), c / 2, 1e-14);
  EXPECT_NEAR(sub(1, 2), c / 2, 1e-14);
  EXPECT_NEAR(sub(0, 0), -c, 1e-14);
  EXPECT_THROW(oris::importer::cotangent_laplacian(v, f, {0, 7}), oris::importer::InputError);
  EXPECT_THROW(oris::importer::cotangent_laplacian(v, f, {1, 1}), oris::importer::InputError);
}

}  // namespace
