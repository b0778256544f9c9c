// The cotangent-weighted Laplacian (Meyer et al. 2002, eq. 8 without the area normalization), the
// regularizer of the out-of-subspace corrective (paper section 4.3, eq. 4):
//   L_ij = 1/2 (cot alpha_ij + cot beta_ij)   for an edge ij, alpha/beta the angles opposite it
//   L_ii = -sum_j L_ij
// Symmetric, rows summing to 0, negative semi-definite; obtuse triangles keep their negative cotangent,
// degenerate ones contribute nothing. Dimensionless (cotangents of any mesh's units). Pure functions.
// Errors: InputError on a bad index. Why no area and no clamping: docs/solve.md, "Step 2: the corrective".
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"

namespace oris::importer {

// Laplacian of the whole mesh: #V x #V.
Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles);

// Laplacian built on the triangles whose three vertices are all in `vertices` (distinct indices into
// `positions`): #vertices x #vertices, row/column i stands for vertex vertices[i]. A vertex in no such
// triangle gets an empty row and column. Throws InputError on an index out of range or repeated.
Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles,
                                                const std::vector<int>& vertices);

}  // namespace oris::importer
