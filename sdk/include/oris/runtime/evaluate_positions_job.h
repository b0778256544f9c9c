// A node's deformed positions into a caller buffer (#V x 3, metres):
//   p = neutral + sum_k w_k target_k + corrective_amount x c,
//   c = (1 - corrective_blend) x corrective0 + corrective_blend x corrective1 on the #C corrective vertices
// (decode_correctives_job.h: the two neighbouring frames, blended here). Target k adds w_k x its deltas
// within |w_k| x NodeLayout::target_max_error_m[k] per component; the entries the layout leaves out move
// no vertex by more than max |w_k| x kLeftOutBudgetM. Float arithmetic; on x86 CPUs with AVX2 + FMA an
// AVX2 (or AVX-512) build picked at run time (the last bit can differ from CPUs without FMA, never between
// threads or calls of one process). No allocation; safe to run concurrently on one clip. Run() returns false.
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
