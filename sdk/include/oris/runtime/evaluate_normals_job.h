// Vertex normals of a node's deformed mesh: per vertex the sum of its triangles' (p1 - p0) x (p2 - p0)
// (area-weighted face normals), normalized; (0, 0, 1) where that sum is zero. Only the vertices whose
// normal can change (a corner of a triangle a target or the corrective moves) are recomputed, the rest
// get the neutral normal; with or without the #V x 4 scratch (the fast path) the bits are the same.
// Float arithmetic; on x86 CPUs with AVX2 + FMA an AVX2 (or AVX-512) build picked at run time (the last
// bit can differ from CPUs without FMA, never between threads or calls of one process). No allocation;
// safe to run concurrently on one clip. Errors: Run() returns false and writes nothing.
#pragma once

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct EvaluateNormalsJob {
  const ClipNode* node = nullptr;
  StridedSpan<const float> positions;  // #V x 3, EvaluatePositionsJob's output
  StridedSpan<float> normals;          // #V x 3 out, unit length; must not overlap positions' elements
  Span<float> scratch;                 // empty, or #V x 4 floats (the sums; no alignment needed; must
                                       // not overlap positions or normals)

  bool Validate() const;
  bool Run() const;  // false (normals untouched) when invalid
};

}  // namespace oris::runtime
