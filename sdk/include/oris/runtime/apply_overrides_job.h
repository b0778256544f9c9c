// Applying compiled overrides (compiled_overrides.h) to a node's #T weights at a capture frame, in
// place. Each override reads the weight the ones before it left (double arithmetic, float out). No
// allocation; safe to run concurrently with one CompiledOverrides and separate weights.
#pragma once

#include "oris/runtime/compiled_overrides.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct ApplyOverridesJob {
  const CompiledOverrides* overrides = nullptr;
  double frame = 0;     // capture frame (fractional), finite; Clip::frame_at(time)
  Span<float> weights;  // #T weights, read and overwritten

  bool Validate() const;  // overrides set, finite frame, weights.size() == overrides->target_count
  bool Run() const;       // false (weights untouched) when invalid
};

}  // namespace oris::runtime
