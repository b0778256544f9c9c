// Deformation transfer [Sumner and Popovic 2004] between rigs that share topology (paper section 5.1):
// the actor's per-triangle deformation gradients carried onto the creature's neutral, in the vertex
// formulation whose matrix (the creature neutral's cotangent Laplacian) is factored once, so each actor
// pose costs 3 back-substitutions. Anchors (given, one per unanchored component, unreached vertices) hold
// the actor's displacement, so any anchor list gives a unique answer. Units: rig units, #V x 3, the same
// for both rigs. Threads: transfer() and transfer_delta() are const: any number at once. Errors:
// InputError naming both files (topology) or the bad index. The energy: docs/retarget.md, "Deformation
// transfer".
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"

namespace oris::importer {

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

}  // namespace oris::importer
