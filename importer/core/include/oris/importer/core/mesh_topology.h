// Mesh topology on triangle meshes: edges, one-rings, edge->triangle incidence, boundary loops, BFS
// rings and shortest edge paths. Pure connectivity (plus edge lengths for shortest paths), libigl-style.
//
// Conventions: F is #F x 3 (vertex indices), V is #V x 3. An "edge" is an unordered vertex pair stored
// (a, b) with a < b; a "directed edge" a -> b is how a triangle (a, b, c) walks its sides a->b, b->c, c->a.
// Pure functions, deterministic; indices are not checked (no errors).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "oris/importer/core/mesh_types.h"

namespace oris::importer {

using Edges = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;  // #E x 2 vertex indices

// Rows of variable length in one array (CSR): the items of row r are items[offsets[r] .. offsets[r + 1]).
struct CompressedRows {
  std::vector<int> offsets{0};  // rows + 1, offsets[0] = 0
  std::vector<int> items;       // offsets.back() entries

  int rows() const { return static_cast<int>(offsets.size()) - 1; }
  std::span<const int> row(int r) const {
    return {items.data() + offsets[static_cast<size_t>(r)],
            static_cast<size_t>(offsets[static_cast<size_t>(r) + 1] - offsets[static_cast<size_t>(r)])};
  }
};

// The unique undirected edges of F, each row (a, b) with a < b, rows sorted lexicographically.
//   F  #F x 3 triangles
//   returns  #E x 2
Edges unique_edges(const Triangles& F);

// Index of the edge {a, b} (either order) in E (as returned by unique_edges), or -1.
int find_edge(const Edges& E, int a, int b);

// Vertex one-rings: row v holds v's neighbours (vertices sharing an edge with v), sorted ascending.
//   F  #F x 3 triangles
//   vertex_count  #V (>= every index in F + 1); isolated vertices get empty rows
//   returns  #V rows
CompressedRows vertex_adjacency(const Triangles& F, int vertex_count);

// Edge -> triangle incidence: row e holds the triangles (row indices of F) that have edge E.row(e),
// ascending. One triangle: a boundary edge; two: an interior edge; more: non-manifold.
//   F  #F x 3 triangles
//   E  #E x 2 edges, as returned by unique_edges(F)
//   returns  #E rows
CompressedRows edge_triangles(const Triangles& F, const Edges& E);

// Boundary edges (sides used by exactly one triangle), directed as their triangle walks them, rows
// sorted lexicographically.
//   F  #F x 3 triangles
//   returns  #B x 2
Edges boundary_edges(const Triangles& F);

// Boundary loops: each an ordered vertex cycle (the last vertex connects back to the first) walking the
// boundary edges in their triangles' direction, so the triangles lie on the left seen from the side the
// triangles' normals point to. At a vertex where the boundary touches itself (a bow-tie), the walk turns
// around that vertex's triangle fan, so loops stay simple. Each loop starts at its smallest vertex
// index; loops are sorted by decreasing length, then lexicographically.
//   F  #F x 3 triangles
//   returns  #L loops
std::vector<std::vector<int>> boundary_loops(const Triangles& F);

// The triangles of F whose three vertices are all in the subset.
//   F  #F x 3 triangles
//   in_subset  #V flags (1: in the subset)
//   returns  #F' x 3, in F's order
Triangles induced_triangles(const Triangles& F, const std::vector<char>& in_subset);

// Boundary loops (as boundary_loops) of the sub-mesh induced by a vertex subset (induced_triangles).
std::vector<std::vector<int>> boundary_loops_of_subset(const Triangles& F, const std::vector<char>& in_subset);

// Hop distance (number of edges) from the nearest source to every vertex, walking only through
// allowed vertices; -1 where unreachable or not allowed.
//   adjacency  #V one-rings (vertex_adjacency)
//   sources  vertex indices at distance 0 (a source that is not allowed is ignored)
//   allowed  #V flags, empty: all vertices allowed
//   returns  #V distances
std::vector<int> graph_distance(const CompressedRows& adjacency, std::span<const int> sources,
                                const std::vector<char>& allowed = {});

// BFS rings: ring k holds the vertices at hop distance k (graph_distance) from the sources, ascending;
// ring 0 is the sources themselves. Stops early when a ring comes out empty.
//   ring_count  the number of rings wanted, 0..ring_count-1
//   returns  <= ring_count rings
std::vector<std::vector<int>> bfs_rings(const CompressedRows& adjacency, std::span<const int> sources, int ring_count,
                                        const std::vector<char>& allowed = {});

// Orders a set of vertices into a cycle along mesh edges, when the set is a simple cycle: every vertex
// has exactly two neighbours in the set and they connect into one cycle. Starts at the smallest vertex
// and goes on to its smaller ring-neighbour. Returns an empty vector when the set is not a simple cycle
// (or has fewer than 3 vertices).
std::vector<int> order_ring_into_cycle(const CompressedRows& adjacency, std::span<const int> ring);

// The shortest path from `from` to `to` along mesh edges (Dijkstra on Euclidean edge lengths of V),
// through allowed vertices only; both ends included. Empty when `to` cannot be reached. Ties are broken
// towards smaller vertex indices, so the result is deterministic.
//   V  #V x 3 positions
//   allowed  #V flags, empty: all
std::vector<int> shortest_edge_path(const CompressedRows& adjacency, const Vertices& V, int from, int to,
                                    const std::vector<char>& allowed = {});

}  // namespace oris::importer
