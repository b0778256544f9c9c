// A node's deformed positions into a caller buffer:
//   p = neutral + sum_k w_k target_k + corrective_amount x c,
//   c = (1 - corrective_blend) x corrective0 + corrective_blend x corrective1 on the #C corrective vertices
// (decode_correctives_job.h: the two neighbouring frames; the blend is fused here so nothing is copied).
// The targets are their quantized runs (NodeLayout): target k adds w_k x its deltas within
// |w_k| x NodeLayout::target_max_error_m[k] (min(its largest |delta component|, 8 mm) / 65534, at
// most 0.122 um) per component, and the entries the layout leaves out move no vertex by more than
// max |w_k| x 1 um (NodeLayout::kLeftOutBudgetM) in all.
// Targets whose |w_k| x largest |component| is under that bound are skipped
// (NodeLayout::target_negligible_weight); the rest are multiply-adds over contiguous runs, evaluated a
// tile of NodeLayout::kTileVertices vertices at a time. Float arithmetic; on x86 CPUs with AVX2 + FMA
// (AVX-512 CPUs too) each 8-float block is one fused multiply-add, picked at run time (the last bit can
// differ from CPUs without FMA, never between threads or calls of one process). No allocation; safe
// to run concurrently on one clip.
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
