// The cotangent-weighted Laplacian (Meyer et al. 2002, eq. 8 without the area normalization), the
// regularizer of the out-of-subspace corrective (paper section 4.3, eq. 4).
//
//   L_ij = 1/2 (cot alpha_ij + cot beta_ij)   for an edge ij, alpha/beta the angles opposite it
//   L_ii = -sum_j L_ij
//
// The plain matrix, NOT divided by the mixed Voronoi area: it is symmetric, its rows sum to 0 and it is
// negative semi-definite (it is minus the P1 finite-element stiffness matrix, x^T L x = -integral
// |grad x|^2), so ||L dV||^2 is a well-posed quadratic regularizer with a symmetric normal matrix. Dividing
// by the area would only re-weight the rows (and lose the symmetry).
//
// Obtuse triangles keep their negative cotangent: clamping it would break linear precision (L * a linear
// field = 0 on a planar mesh) while the matrix stays semi-definite without it. Degenerate triangles
// (area <= 1e-12 x the sum of squared edge lengths) contribute nothing.
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "oris/importer/blendshape_rig.h"

namespace oris {

// Laplacian of the whole mesh: #V x #V.
Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles);

// Laplacian built on the triangles whose three vertices are all in `vertices` (distinct indices into
// `positions`): #vertices x #vertices, row/column i stands for vertex vertices[i]. A vertex in no such
// triangle gets an empty row and column. Throws InputError on an index out of range or repeated.
Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles,
                                                const std::vector<int>& vertices);

}  // namespace oris
