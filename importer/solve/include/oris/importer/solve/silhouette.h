// Silhouette edges of a triangle mesh seen from a camera centre C (paper 4.2: "an edge shared by a
// visible and a hidden polygon"): a mesh edge between a triangle that faces C and one that does not; a
// counter-clockwise triangle (a, b, c) faces C when (C - a) . ((b - a) x (c - a)) > 0. No depth test
// (docs/solve.md, "Contours and lids"). Units: rig units. Pure functions; indices are not checked.
//
//   SilhouetteTopology topo = silhouette_topology(rig.triangles);  // once per shot
//   int n = count_silhouette_edges(topo, V, camera_centre(camera.projection), candidate.vertices);
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/core/mesh_topology.h"

namespace oris::importer {

// Connectivity the silhouette test needs, built once per shot (the triangles do not change).
struct SilhouetteTopology {
  Triangles triangles;            // #F x 3
  Edges edges;                    // #E x 2, unique_edges(triangles)
  CompressedRows edge_triangles;  // #E rows: the triangles on each edge (mesh_topology.h)
};

SilhouetteTopology silhouette_topology(const Triangles& F);


// Whether triangle t of F faces the point C (rig units): (C - a) . ((b - a) x (c - a)) > 0. A
// degenerate (zero-area) triangle faces nothing.
bool triangle_faces(const Vertices& V, const Triangles& F, int t, const Eigen::Vector3d& C);

// Front-facing flags of every triangle of F seen from C: #F entries, 1 = faces C.
std::vector<char> front_facing_triangles(const Vertices& V, const Triangles& F, const Eigen::Vector3d& C);

// Whether the mesh edge {a, b} is a silhouette edge seen from C: among the triangles on it, one faces C
// and another does not. Boundary edges (one triangle) and pairs that are not mesh edges are not
// silhouette edges; on a non-manifold edge (3+ triangles) any facing / non-facing pair counts.
bool is_silhouette_edge(const SilhouetteTopology& topology, const Vertices& V, const Eigen::Vector3d& C, int a, int b);

// The number of silhouette edges among the chain's edges chain[i] - chain[i + 1] (#chain - 1 of
// them), seen from C. Only the triangles on those edges are tested, so this costs O(#chain).
//   V  #V x 3 the mesh, rig units;  chain  vertex indices along mesh edges
int count_silhouette_edges(const SilhouetteTopology& topology, const Vertices& V, const Eigen::Vector3d& C,
                           std::span<const int> chain);

}  // namespace oris::importer
