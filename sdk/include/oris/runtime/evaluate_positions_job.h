// A node's deformed positions into a caller buffer (#V x 3, metres):
//   p = neutral + sum_k w_k target_k + corrective_amount x c,
//   c = (1 - corrective_blend) x corrective0 + corrective_blend x corrective1 on the #C corrective vertices
// (decode_correctives_job.h: the two neighbouring frames, blended here). Target k adds w_k x its
// quantized deltas within |w_k| x min(its largest |component|, 8 mm) / 65534 per component; the smallest
// entries at a vertex, at most 1 um together, are left out (at most max |w_k| x 1 um a vertex). Float
// arithmetic; on x86 CPUs with AVX2 + FMA an AVX2 (or AVX-512) build picked at run time (the last bit can
// differ from CPUs without FMA, never between threads or calls of one process). Metres. No allocation;
// safe to run concurrently on one clip. Errors: Run() returns false and writes nothing.
#pragma once

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct EvaluatePositionsJob {
  const ClipNode* node = nullptr;
  Span<const float> weights;      // #T, after overrides
  Span<const float> corrective0;  // #C x 3 or empty: no corrective
  Span<const float> corrective1;  // #C x 3, or empty when corrective_blend is 0
  float corrective_blend = 0;     // 0 .. 1
  float corrective_amount = 1;    // 0 .. 1 (the overrides' corrective_amount)
  StridedSpan<float> positions;   // #V x 3 out, metres
  Span<float> scratch;            // #V x 3 when positions is not packed (byte_stride != 12), else unused

  bool Validate() const;
  bool Run() const;  // false (positions untouched) when invalid
};

}  // namespace oris::runtime
