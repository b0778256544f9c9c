#include "oris/importer/core/mesh_topology.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace oris::importer {

namespace {

// Rows from (row, item) pairs: sorted by row then item, duplicates kept.
CompressedRows compress(int rows, std::vector<std::pair<int, int>> pairs) {
  std::sort(pairs.begin(), pairs.end());
  CompressedRows out;
  out.offsets.assign(static_cast<size_t>(rows) + 1, 0);
  out.items.reserve(pairs.size());
  for (const auto& [r, item] : pairs) {
    ++out.offsets[static_cast<size_t>(r) + 1];
    out.items.push_back(item);
  }
  for (size_t r = 1; r < out.offsets.size(); ++r) out.offsets[r] += out.offsets[r - 1];
  return out;
}

bool allowed_at(const std::vector<char>& allowed, int v) {
  return allowed.empty() || allowed[static_cast<size_t>(v)] != 0;
}

// Triangles incident to each vertex (rows of F's indices).
CompressedRows vertex_triangles(const Triangles& F, int vertex_count) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<size_t>(F.rows()) * 3);
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) pairs.emplace_back(F(t, k), t);
  return compress(vertex_count, std::move(pairs));
}

// The vertex that follows `v` in triangle t's walk (v must be a corner of t).
int next_in_triangle(const Triangles& F, int t, int v) {
  for (int k = 0; k < 3; ++k)
    if (F(t, k) == v) return F(t, (k + 1) % 3);
  return -1;
}

bool triangle_has(const Triangles& F, int t, int v) { return F(t, 0) == v || F(t, 1) == v || F(t, 2) == v; }

}  // namespace

Edges unique_edges(const Triangles& F) {
  std::vector<std::pair<int, int>> all;
  all.reserve(static_cast<size_t>(F.rows()) * 3);
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a != b) all.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  Edges E(static_cast<Eigen::Index>(all.size()), 2);
  for (size_t e = 0; e < all.size(); ++e) E.row(static_cast<Eigen::Index>(e)) << all[e].first, all[e].second;
  return E;
}

int find_edge(const Edges& E, int a, int b) {
  if (a > b) std::swap(a, b);
  Eigen::Index lo = 0, hi = E.rows();
  while (lo < hi) {
    const Eigen::Index mid = (lo + hi) / 2;
    if (E(mid, 0) < a || (E(mid, 0) == a && E(mid, 1) < b)) lo = mid + 1;
    else hi = mid;
  }
  return (lo < E.rows() && E(lo, 0) == a && E(lo, 1) == b) ? static_cast<int>(lo) : -1;
}

CompressedRows vertex_adjacency(const Triangles& F, int vertex_count) {
  const Edges E = unique_edges(F);
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<size_t>(E.rows()) * 2);
  for (int e = 0; e < E.rows(); ++e) {
    pairs.emplace_back(E(e, 0), E(e, 1));
    pairs.emplace_back(E(e, 1), E(e, 0));
  }
  return compress(vertex_count, std::move(pairs));
}

CompressedRows edge_triangles(const Triangles& F, const Edges& E) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<size_t>(F.rows()) * 3);
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int e = find_edge(E, F(t, k), F(t, (k + 1) % 3));
      if (e >= 0) pairs.emplace_back(e, t);
    }
  // A degenerate triangle listing one edge twice counts once.
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return compress(static_cast<int>(E.rows()), std::move(pairs));
}

Edges boundary_edges(const Triangles& F) {
  const Edges E = unique_edges(F);
  const CompressedRows incidence = edge_triangles(F, E);
  std::vector<std::pair<int, int>> directed;
  for (int e = 0; e < E.rows(); ++e) {
    if (incidence.row(e).size() != 1) continue;
    const int t = incidence.row(e)[0], a = E(e, 0), b = E(e, 1);
    if (next_in_triangle(F, t, a) == b) directed.emplace_back(a, b);
    else directed.emplace_back(b, a);
  }
  std::sort(directed.begin(), directed.end());
  Edges B(static_cast<Eigen::Index>(directed.size()), 2);
  for (size_t i = 0; i < directed.size(); ++i)
    B.row(static_cast<Eigen::Index>(i)) << directed[i].first, directed[i].second;
  return B;
}

std::vector<std::vector<int>> boundary_loops(const Triangles& F) {
  if (F.rows() == 0) return {};
  const int vertex_count = F.maxCoeff() + 1;
  const Edges E = unique_edges(F);
  const CompressedRows incidence = edge_triangles(F, E);
  const Edges B = boundary_edges(F);
  const CompressedRows around = vertex_triangles(F, vertex_count);
  auto is_boundary = [&](int a, int b) {
    const int e = find_edge(E, a, b);
    return e >= 0 && incidence.row(e).size() == 1;
  };
  // Outgoing boundary edges per vertex (indices into B's rows, which are sorted by tail).
  std::vector<int> first_out(static_cast<size_t>(vertex_count) + 1, 0);
  for (int i = 0; i < B.rows(); ++i) ++first_out[static_cast<size_t>(B(i, 0)) + 1];
  for (size_t v = 1; v < first_out.size(); ++v) first_out[v] += first_out[v - 1];
  auto find_directed = [&](int a, int b) {
    for (int i = first_out[static_cast<size_t>(a)]; i < first_out[static_cast<size_t>(a) + 1]; ++i)
      if (B(i, 1) == b) return i;
    return -1;
  };
  // The boundary edge leaving b after arriving by a -> b: turn around b through the fan of triangles
  // that starts at a -> b's triangle until a boundary side leaves b.
  auto next_edge = [&](int arriving) -> int {
    const int a = B(arriving, 0), b = B(arriving, 1);
    const int outgoing = first_out[static_cast<size_t>(b) + 1] - first_out[static_cast<size_t>(b)];
    if (outgoing == 1) return first_out[static_cast<size_t>(b)];
    if (outgoing == 0) return -1;
    int t = incidence.row(find_edge(E, a, b))[0];
    for (size_t guard = 0; guard <= around.row(b).size(); ++guard) {
      const int x = next_in_triangle(F, t, b);  // t walks b -> x
      if (is_boundary(b, x)) return find_directed(b, x);
      int next_t = -1;
      for (int u : incidence.row(find_edge(E, b, x)))
        if (u != t && triangle_has(F, u, b)) next_t = u;
      if (next_t < 0) break;
      t = next_t;
    }
    return first_out[static_cast<size_t>(b)];  // inconsistent orientation: any outgoing edge
  };

  std::vector<char> used(static_cast<size_t>(B.rows()), 0);
  std::vector<std::vector<int>> loops;
  for (int start = 0; start < B.rows(); ++start) {
    if (used[static_cast<size_t>(start)]) continue;
    std::vector<int> loop;
    int e = start;
    while (e >= 0 && !used[static_cast<size_t>(e)]) {
      used[static_cast<size_t>(e)] = 1;
      loop.push_back(B(e, 0));
      e = next_edge(e);
    }
    if (loop.size() < 2) continue;
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(), [](const auto& x, const auto& y) {
    return x.size() != y.size() ? x.size() > y.size() : x < y;
  });
  return loops;
}

Triangles induced_triangles(const Triangles& F, const std::vector<char>& in_subset) {
  std::vector<int> kept;
  for (int t = 0; t < F.rows(); ++t) {
    bool all_in = true;
    for (int k = 0; k < 3; ++k) {
      const int v = F(t, k);
      all_in = all_in && v >= 0 && static_cast<size_t>(v) < in_subset.size() && in_subset[static_cast<size_t>(v)];
    }
    if (all_in) kept.push_back(t);
  }
  Triangles out(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = F.row(kept[i]);
  return out;
}

std::vector<std::vector<int>> boundary_loops_of_subset(const Triangles& F, const std::vector<char>& in_subset) {
  return boundary_loops(induced_triangles(F, in_subset));
}

std::vector<int> graph_distance(const CompressedRows& adjacency, std::span<const int> sources,
                                const std::vector<char>& allowed) {
  std::vector<int> distance(static_cast<size_t>(adjacency.rows()), -1);
  std::vector<int> frontier;
  for (int s : sources)
    if (s >= 0 && s < adjacency.rows() && allowed_at(allowed, s) && distance[static_cast<size_t>(s)] < 0) {
      distance[static_cast<size_t>(s)] = 0;
      frontier.push_back(s);
    }
  for (size_t head = 0; head < frontier.size(); ++head) {
    const int v = frontier[head];
    for (int n : adjacency.row(v))
      if (distance[static_cast<size_t>(n)] < 0 && allowed_at(allowed, n)) {
        distance[static_cast<size_t>(n)] = distance[static_cast<size_t>(v)] + 1;
        frontier.push_back(n);
      }
  }
  return distance;
}

std::vector<std::vector<int>> bfs_rings(const CompressedRows& adjacency, std::span<const int> sources, int ring_count,
                                        const std::vector<char>& allowed) {
  const std::vector<int> distance = graph_distance(adjacency, sources, allowed);
  std::vector<std::vector<int>> rings(static_cast<size_t>(std::max(0, ring_count)));
  for (int v = 0; v < adjacency.rows(); ++v) {
    const int d = distance[static_cast<size_t>(v)];
    if (d >= 0 && d < ring_count) rings[static_cast<size_t>(d)].push_back(v);
  }
  for (size_t k = 0; k < rings.size(); ++k)
    if (rings[k].empty()) {
      rings.resize(k);
      break;
    }
  return rings;
}

std::vector<int> order_ring_into_cycle(const CompressedRows& adjacency, std::span<const int> ring) {
  if (ring.size() < 3) return {};
  std::vector<int> members(ring.begin(), ring.end());
  std::sort(members.begin(), members.end());
  if (std::adjacent_find(members.begin(), members.end()) != members.end()) return {};
  auto in_ring = [&](int v) { return std::binary_search(members.begin(), members.end(), v); };
  auto ring_neighbours = [&](int v) {
    std::vector<int> out;
    for (int n : adjacency.row(v))
      if (in_ring(n)) out.push_back(n);
    return out;  // ascending, as the one-ring is
  };
  for (int v : members)
    if (ring_neighbours(v).size() != 2) return {};
  std::vector<int> cycle{members.front()};
  int previous = members.front(), current = ring_neighbours(members.front())[0];
  while (current != members.front()) {
    cycle.push_back(current);
    const std::vector<int> n = ring_neighbours(current);
    const int next = n[0] == previous ? n[1] : n[0];
    previous = current;
    current = next;
    if (cycle.size() > members.size()) return {};
  }
  if (cycle.size() != members.size()) return {};  // several disjoint cycles
  return cycle;
}

std::vector<int> shortest_edge_path(const CompressedRows& adjacency, const Vertices& V, int from, int to,
                                    const std::vector<char>& allowed) {
  const int n = adjacency.rows();
  if (from < 0 || to < 0 || from >= n || to >= n || !allowed_at(allowed, from) || !allowed_at(allowed, to)) return {};
  std::vector<double> distance(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> previous(static_cast<size_t>(n), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  distance[static_cast<size_t>(from)] = 0.0;
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[static_cast<size_t>(v)]) continue;
    if (v == to) break;
    for (int u : adjacency.row(v)) {
      if (!allowed_at(allowed, u)) continue;
      const double candidate = d + (V.row(u) - V.row(v)).norm();
      if (candidate < distance[static_cast<size_t>(u)]) {
        distance[static_cast<size_t>(u)] = candidate;
        previous[static_cast<size_t>(u)] = v;
        queue.emplace(candidate, u);
      }
    }
  }
  if (previous[static_cast<size_t>(to)] < 0 && to != from) return {};
  std::vector<int> path;
  for (int v = to; v >= 0; v = previous[static_cast<size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace oris::importer
