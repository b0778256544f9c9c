// Deformation transfer [Sumner and Popovic 2004] between rigs that share topology (paper section 5.1):
// the actor's per-triangle deformation gradients, carried onto the creature's neutral.
//
// Source gradient of triangle j (Sumner-Popovic's fourth vertex: v4 = v1 + e1 x e2 / sqrt(|e1 x e2|)):
//   S_j = [e1' e2' n'] [e1 e2 n]^-1             (3 x 3; edges and scaled normal of the actor pose / neutral)
// Creature pose C (#V x 3) minimizes, over the triangles of the creature neutral C0,
//   E(C) = sum_j area_j || T_j(C) - S_j P_j ||_F^2,   T_j(C) = E_j(C) pinv(E_j(C0))
// where E_j is a triangle's 3 x 2 edge matrix and P_j = E_j(C0) pinv(E_j(C0)) the projector onto the
// creature triangle's plane: the vertex formulation in which Sumner-Popovic's fourth vertex is eliminated
// (Botsch, Sumner, Pauly and Gross 2006). Its normal equations, per coordinate,
//   L x = sum_j area_j D_j S_j^T               (L = sum_j area_j D_j D_j^T: the cotangent Laplacian)
// have a matrix that depends on the creature neutral only: it is factored once (sparse LDLT) and every
// actor pose costs a right-hand side and a back-substitution (3 right-hand sides).
//
// Anchors make the system well posed: an anchor vertex is held at its creature-neutral position plus
// the actor's displacement there (zero on a fixed border the shapes leave alone). Every connected
// component without an anchor gets one (its smallest vertex index), and vertices that no usable
// triangle reaches are anchors too, so any anchor list (even an empty one) gives a unique answer.
// Retargeting the actor onto itself (C0 = A0) reproduces every actor pose exactly.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "oris/importer/blendshape_rig.h"

namespace oris {

// Throws InputError when the creature does not share the actor's topology: another vertex count, another
// triangle count, or another triangle list (the first differing triangle is named). The message names
// both files.
void require_shared_topology(int actor_vertex_count, const Triangles& actor_triangles, const std::string& actor_file,
                             int creature_vertex_count, const Triangles& creature_triangles,
                             const std::string& creature_file);
void require_shared_topology(const BlendshapeRig& actor, const std::string& actor_file, const BlendshapeRig& creature,
                             const std::string& creature_file);

class DeformationTransfer {
 public:
  // actor_neutral, creature_neutral  #V x 3, rig units (the same units for both)
  // triangles  #F x 3, shared by both
  // anchors  vertex indices held as described above (duplicates are fine)
  // Throws InputError when the sizes disagree or an index is outside the mesh; the factorization of a
  // well-posed system cannot fail, so a failure there is reported as InputError too (non-finite input).
  DeformationTransfer(const Vertices& actor_neutral, const Vertices& creature_neutral, const Triangles& triangles,
                      std::span<const int> anchors);
  ~DeformationTransfer();
  DeformationTransfer(DeformationTransfer&&) noexcept;
  DeformationTransfer& operator=(DeformationTransfer&&) noexcept;

  // The creature pose for an actor pose (#V x 3, the actor's topology and units). Thread-safe (const).
  Vertices transfer(const Vertices& actor_pose) const;
  // The same for displacements: creature delta (pose - creature neutral) of an actor delta
  // (pose - actor neutral), e.g. a blendshape.
  Vertices transfer_delta(const Vertices& actor_delta) const;

  int vertex_count() const;
  // Every held vertex (the given anchors, one per unanchored component, unreached vertices), ascending.
  const std::vector<int>& anchors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The creature rig: `creature_neutral` with every actor blendshape deformation-transferred onto it (same
// names, same order, same triangles and units as `actor`). `on_shape(done, total)`, when given, is called
// after each shape.
BlendshapeRig transfer_blendshapes(const BlendshapeRig& actor, const Vertices& creature_neutral,
                                   std::span<const int> anchors,
                                   const std::function<void(int done, int total)>& on_shape = {});

}  // namespace oris
