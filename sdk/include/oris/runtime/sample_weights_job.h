// Sampling a weight track at a time, as glTF 2.0 defines its interpolations (#T weights out):
//   before the first key: the first key's value; after the last: the last key's value;
//   STEP        v_k for t_k <= t < t_{k+1};
//   LINEAR      (1 - s) v_k + s v_{k+1}, s = (t - t_k) / (t_{k+1} - t_k);
//   CUBICSPLINE (2s^3 - 3s^2 + 1) v_k + d (s^3 - 2s^2 + s) b_k + (-2s^3 + 3s^2) v_{k+1} + d (s^3 - s^2) a_{k+1},
//               d = t_{k+1} - t_k, b_k key k's out-tangent, a_{k+1} key k+1's in-tangent.
// Evaluated in double, written as float. No allocation; safe to run concurrently on a shared track.
#pragma once

#include "oris/runtime/clip.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

struct SampleWeightsJob {
  const WeightTrack* track = nullptr;
  double time_s = 0;        // seconds, finite
  size_t target_count = 0;  // #T: the track's values per key (ClipNode::target_count())
  Span<float> output;       // #T weights

  // A track whose values hold #K x #T (x 3 for CUBICSPLINE) floats, at least one key, a finite time
  // and an output of #T floats.
  bool Validate() const;
  bool Run() const;  // Validate(), then samples; false (output untouched) when invalid
};

}  // namespace oris::runtime
