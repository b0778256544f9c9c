// Vertex normals of a node's deformed mesh: per vertex the sum of its triangles' (p1 - p0) x (p2 - p0)
// (area-weighted face normals), normalized; (0, 0, 1) where that sum is zero. Only the vertices whose
// normal can change (NodeLayout::normal_vertices) are recomputed: the moving triangles' face normals
// into `scratch` first, then per vertex the precomputed sum of its static triangles plus its moving
// ones (a gather, in a fixed order); the rest get the neutral normal. Float arithmetic; on x86 CPUs
// with AVX2 + FMA an AVX2 build picked at run time (the last bit can differ from other CPUs, never
// between threads or calls of one process). No allocation; safe to run concurrently on one clip.
#pragma once

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct EvaluateNormalsJob {
  const ClipNode* node = nullptr;
  StridedSpan<const float> positions;  // #V x 3, EvaluatePositionsJob's output
  StridedSpan<float> normals;          // #V x 3 out, unit length; must not overlap positions' elements
  Span<float> scratch;                 // NodeLayout::moving_triangles.size() floats (#D x 3)

  bool Validate() const;
  bool Run() const;  // false (normals untouched) when invalid
};

}  // namespace oris::runtime
