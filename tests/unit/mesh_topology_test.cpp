#include "oris/importer/core/mesh_topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "oris/importer/core/sphere_fit.h"

using namespace oris::importer;

namespace {

using oris::importer::CompressedRows;
using oris::importer::Triangles;
using oris::importer::Vertices;

// An n x n vertex grid in the z = 0 plane (vertex (i, j) = index j * n + i at x = i, y = j), each unit
// quad split into two triangles, counter-clockwise seen from +Z. The diagonals point away from the
// centre vertex c = (n - 1) / 2, so hop distance from the centre equals Chebyshev distance. With
// `hole`, the four quads around the centre are left out (the centre vertex is then isolated).
struct Grid {
  Vertices V;
  Triangles F;
  int n = 0;
  int at(int i, int j) const { return j * n + i; }
  int chebyshev(int v) const {
    const int c = (n - 1) / 2;
    return std::max(std::abs(v % n - c), std::abs(v / n - c));
  }
};

Grid make_grid(int n, bool hole) {
  Grid g;
  g.n = n;
  const int c = (n - 1) / 2;
  g.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.V.row(g.at(i, j)) << i, j, 0.0;
  std::vector<std::array<int, 3>> tris;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      if (hole && (i == c || i == c - 1) && (j == c || j == c - 1)) continue;
      const int a = g.at(i, j), b = g.at(i + 1, j), d = g.at(i + 1, j + 1), e = g.at(i, j + 1);
      const bool left = i < c, below = j < c;
      if (left == below) {  // lower-left or upper-right quadrant: diagonal a-d
        tris.push_back({a, b, d});
        tris.push_back({a, d, e});
      } else {  // diagonal b-e
        tris.push_back({a, b, e});
        tris.push_back({b, d, e});
      }
    }
  g.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) g.F.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2];
  return g;
}

// A unit cube, two triangles per side, wound counter-clockwise seen from outside.
Triangles cube_triangles() {
  Triangles F(12, 3);
  F << 0, 2, 1, 0, 3, 2,  // z = 0
      4, 5, 6, 4, 6, 7,   // z = 1
      0, 1, 5, 0, 5, 4,   // y = 0
      2, 3, 7, 2, 7, 6,   // y = 1
      1, 2, 6, 1, 6, 5,   // x = 1
      0, 4, 7, 0, 7, 3;   // x = 0
  return F;
}

bool adjacent(const CompressedRows& adjacency, int a, int b) {
  const auto row = adjacency.row(a);
  return std::find(row.begin(), row.end(), b) != row.end();
}

void expect_cycle_follows_edges(const CompressedRows& adjacency, const std::vector<int>& cycle) {
  for (size_t i = 0; i < cycle.size(); ++i)
    EXPECT_TRUE(adjacent(adjacency, cycle[i], cycle[(i + 1) % cycle.size()])) << "step " << i;
}

TEST(MeshTopology, CubeHasEighteenEdgesAndNoBoundary) {
  const Triangles F = cube_triangles();
  const oris::importer::Edges E = oris::importer::unique_edges(F);
  EXPECT_EQ(E.rows(), 18);  // 12 cube edges + 6 face diagonals
  for (int e = 0; e < E.rows(); ++e) {
    EXPECT_LT(E(e, 0), E(e, 1));
    if (e > 0) {
      EXPECT_TRUE(E(e - 1, 0) < E(e, 0) || (E(e - 1, 0) == E(e, 0) && E(e - 1, 1) < E(e, 1)));
    }
    EXPECT_EQ(oris::importer::find_edge(E, E(e, 1), E(e, 0)), e);
  }
  EXPECT_EQ(oris::importer::find_edge(E, 0, 6), -1);  // the cube's body diagonal is no edge
  const CompressedRows incidence = oris::importer::edge_triangles(F, E);
  for (int e = 0; e < E.rows(); ++e) EXPECT_EQ(incidence.row(e).size(), 2u);
  EXPECT_EQ(oris::importer::boundary_edges(F).rows(), 0);
  EXPECT_TRUE(oris::importer::boundary_loops(F).empty());
  const CompressedRows adjacency = oris::importer::vertex_adjacency(F, 8);
  EXPECT_EQ(adjacency.items.size(), 36u);  // 2 x 18
  for (int v = 0; v < 8; ++v) {
    EXPECT_TRUE(std::is_sorted(adjacency.row(v).begin(), adjacency.row(v).end()));
    EXPECT_FALSE(adjacent(adjacency, v, v));
  }
}

TEST(MeshTopology, OneTriangleIsItsOwnBoundaryLoop) {
  Triangles F(1, 3);
  F << 2, 0, 1;
  const oris::importer::Edges B = oris::importer::boundary_edges(F);
  ASSERT_EQ(B.rows(), 3);
  EXPECT_EQ(B(0, 0), 0);  // directed as the triangle walks: 0->1, 1->2, 2->0
  EXPECT_EQ(B(0, 1), 1);
  const auto loops = oris::importer::boundary_loops(F);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0], (std::vector<int>{0, 1, 2}));
}

TEST(MeshTopology, BowTieGivesTwoLoops) {
  // Two triangles touching at vertex 0 only: the walk turns around 0's fan and keeps them apart.
  Triangles F(2, 3);
  F << 0, 1, 2, 0, 3, 4;
  const auto loops = oris::importer::boundary_loops(F);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(loops[1], (std::vector<int>{0, 3, 4}));
}

TEST(MeshTopology, GridWithHoleHasOuterAndHoleLoops) {
  const Grid g = make_grid(7, true);
  EXPECT_EQ(g.F.rows(), 2 * (36 - 4));
  const auto loops = oris::importer::boundary_loops(g.F);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 24u);  // 4 x 6 around the outside
  EXPECT_EQ(loops[1].size(), 8u);   // around the 2 x 2 quad hole
  const CompressedRows adjacency = oris::importer::vertex_adjacency(g.F, g.n * g.n);
  for (const auto& loop : loops) expect_cycle_follows_edges(adjacency, loop);
  for (int v : loops[0]) EXPECT_EQ(g.chebyshev(v), 3);
  for (int v : loops[1]) EXPECT_EQ(g.chebyshev(v), 1);
  EXPECT_TRUE(adjacency.row(g.at(3, 3)).empty());  // the hole's centre is isolated
  // Triangles lie on the left of the outer loop seen from +Z: it runs counter-clockwise.
  double area2 = 0.0;
  for (size_t i = 0; i < loops[0].size(); ++i) {
    const auto p = g.V.row(loops[0][i]), q = g.V.row(loops[0][(i + 1) % loops[0].size()]);
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_DOUBLE_EQ(area2, 2.0 * 36.0);
}

TEST(MeshTopology, RingsAroundTheHoleAreSquares) {
  const Grid g = make_grid(7, true);
  const CompressedRows adjacency = oris::importer::vertex_adjacency(g.F, g.n * g.n);
  const auto hole = oris::importer::boundary_loops(g.F)[1];
  const auto rings = oris::importer::bfs_rings(adjacency, hole, 5);
  ASSERT_EQ(rings.size(), 3u);  // the grid ends at Chebyshev distance 3
  for (size_t k = 0; k < rings.size(); ++k) {
    EXPECT_EQ(rings[k].size(), 8 * (k + 1)) << "ring " << k;
    for (int v : rings[k]) EXPECT_EQ(g.chebyshev(v), static_cast<int>(k) + 1);
    const std::vector<int> cycle = oris::importer::order_ring_into_cycle(adjacency, rings[k]);
    ASSERT_EQ(cycle.size(), rings[k].size()) << "ring " << k;
    EXPECT_EQ(cycle.front(), *std::min_element(rings[k].begin(), rings[k].end()));
    expect_cycle_follows_edges(adjacency, cycle);
    EXPECT_EQ(std::set<int>(cycle.begin(), cycle.end()), std::set<int>(rings[k].begin(), rings[k].end()));
  }
  // Two rings together are no single cycle.
  std::vector<int> both = rings[0];
  both.insert(both.end(), rings[1].begin(), rings[1].end());
  EXPECT_TRUE(oris::importer::order_ring_into_cycle(adjacency, both).empty());
  // A ring with a gap is no cycle.
  std::vector<int> gap(rings[1].begin() + 1, rings[1].end());
  EXPECT_TRUE(oris::importer::order_ring_into_cycle(adjacency, gap).empty());
}

TEST(MeshTopology, GraphDistanceHonoursAllowedVertices) {
  const Grid g = make_grid(7, false);
  const CompressedRows adjacency = oris::importer::vertex_adjacency(g.F, g.n * g.n);
  const std::vector<int> source{g.at(3, 3)};
  const std::vector<int> d = oris::importer::graph_distance(adjacency, source);
  for (int v = 0; v < g.n * g.n; ++v) EXPECT_EQ(d[static_cast<size_t>(v)], g.chebyshev(v));
  // Only the bottom row (j = 0) and the left column (i = 0) allowed, source at (6, 0).
  std::vector<char> allowed(static_cast<size_t>(g.n * g.n), 0);
  for (int i = 0; i < g.n; ++i) allowed[static_cast<size_t>(g.at(i, 0))] = allowed[static_cast<size_t>(g.at(0, i))] = 1;
  const std::vector<int> from_corner{g.at(6, 0)};
  const std::vector<int> l = oris::importer::graph_distance(adjacency, from_corner, allowed);
  EXPECT_EQ(l[static_cast<size_t>(g.at(0, 6))], 12);
  EXPECT_EQ(l[static_cast<size_t>(g.at(3, 3))], -1);
}

TEST(MeshTopology, SubsetBoundaryIsTheInducedSquare) {
  const Grid g = make_grid(7, false);
  std::vector<char> inner(static_cast<size_t>(g.n * g.n), 0);
  for (int v = 0; v < g.n * g.n; ++v) inner[static_cast<size_t>(v)] = g.chebyshev(v) <= 2;
  EXPECT_EQ(oris::importer::induced_triangles(g.F, inner).rows(), 2 * 16);
  const auto loops = oris::importer::boundary_loops_of_subset(g.F, inner);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 16u);
  for (int v : loops[0]) EXPECT_EQ(g.chebyshev(v), 2);
}

TEST(MeshTopology, ShortestEdgePathGoesAroundTheHole) {
  const Grid g = make_grid(7, true);
  const CompressedRows adjacency = oris::importer::vertex_adjacency(g.F, g.n * g.n);
  const std::vector<int> path = oris::importer::shortest_edge_path(adjacency, g.V, g.at(2, 3), g.at(4, 3));
  ASSERT_EQ(path.size(), 5u);  // around two sides of the hole: 4 unit edges
  EXPECT_EQ(path.front(), g.at(2, 3));
  EXPECT_EQ(path.back(), g.at(4, 3));
  double length = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_TRUE(adjacent(adjacency, path[i], path[i + 1]));
    length += (g.V.row(path[i]) - g.V.row(path[i + 1])).norm();
  }
  EXPECT_DOUBLE_EQ(length, 4.0);
  EXPECT_EQ(oris::importer::shortest_edge_path(adjacency, g.V, g.at(2, 3), g.at(2, 3)), std::vector<int>{g.at(2, 3)});
  EXPECT_TRUE(oris::importer::shortest_edge_path(adjacency, g.V, g.at(2, 3), g.at(3, 3)).empty());  // isolated centre
  // Along the bottom row only.
  std::vector<char> row0(static_cast<size_t>(g.n * g.n), 0);
  for (int i = 0; i < g.n; ++i) row0[static_cast<size_t>(g.at(i, 0))] = 1;
  EXPECT_EQ(oris::importer::shortest_edge_path(adjacency, g.V, g.at(0, 0), g.at(6, 0), row0).size(), 7u);
}

TEST(SphereFit, RecoversAKnownSphereFromACap) {
  const Eigen::Vector3d centre(1.0, -2.0, 3.0);
  const double radius = 0.8;
  Vertices V(60, 3);
  for (int i = 0; i < 60; ++i) {  // a cap within 40 degrees of +Z
    const double polar = 0.7 * (i % 6 + 1) / 6.0, azimuth = 2.0 * M_PI * (i / 6) / 10.0;
    V.row(i) = (centre + radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                                                  std::cos(polar))).transpose();
  }
  std::vector<int> all(60);
  for (int i = 0; i < 60; ++i) all[static_cast<size_t>(i)] = i;
  const oris::importer::SphereFit fit = oris::importer::fit_sphere(V, all);
  EXPECT_NEAR((fit.center - centre).norm(), 0.0, 1e-9);
  EXPECT_NEAR(fit.radius, radius, 1e-9);
  EXPECT_LT(fit.rms, 1e-9);
  // A point pushed out by 0.1 shows up in the residual.
  V(0, 2) += 0.1;
  EXPECT_GT(oris::importer::fit_sphere(V, all).rms, 1e-3);
}

TEST(SphereFit, RejectsCoplanarPoints) {
  const Grid g = make_grid(3, false);
  std::vector<int> all(9);
  for (int i = 0; i < 9; ++i) all[static_cast<size_t>(i)] = i;
  EXPECT_THROW(oris::importer::fit_sphere(g.V, all), std::invalid_argument);
  EXPECT_THROW(oris::importer::fit_sphere(g.V, std::vector<int>{0, 1, 2}), std::invalid_argument);
}

}  // namespace
