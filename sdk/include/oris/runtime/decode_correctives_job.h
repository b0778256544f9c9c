// Decoding a node's exact correctives (#C x 3 deltas, metres) at a sample position. Between two samples
// the job blends the two neighbouring frames linearly, c = (1 - a) d_k + a d_{k+1} (k = floor(sample),
// a = sample - k), as the clip's LINEAR weights do between the same samples, so a game drawing faster
// than the clip's fps sees no step at each sample; a whole sample (a = 0) decodes d_k alone. No
// allocation; safe to run concurrently on one clip with separate outputs. Errors: Run() and
// decode_corrective_frame() return false.
#pragma once

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct DecodeCorrectivesJob {
  const ClipNode* node = nullptr;  // a node with correctives
  int frame_count = 0;             // the clip's frame_count
  double sample = 0;               // fractional sample, Clip::sample_at(time); clamped to [0, frame_count - 1]
  Span<float> output;              // #C x 3
  Span<float> scratch;             // #C x 3 for the second frame; may be empty when sample is whole

  bool Validate() const;
  bool Run() const;  // false (output untouched or partial) when invalid
};

}  // namespace oris::runtime
