// Applying compiled overrides (sdk/include/oris/runtime/apply_overrides_job.h).
#include "oris/runtime/apply_overrides_job.h"

#include <algorithm>
#include <cmath>

namespace oris::runtime {

namespace {

// The fade ramp of compiled_overrides.h at capture frame `frame` (1 when !o.ramped).
double override_ramp(const CompiledOverride& o, double frame) {
  if (!o.ramped) return 1.0;
  const double in = (frame - (o.first_frame - 1.0)) / (o.fade_in + 1.0);
  const double out = ((o.last_frame + 1.0) - frame) / (o.fade_out + 1.0);
  return std::clamp(std::min(in, out), 0.0, 1.0);
}

}  // namespace

bool ApplyOverridesJob::Validate() const {
  return overrides && std::isfinite(frame) && weights.size() == overrides->target_count &&
         (weights.empty() || weights.data());
}

bool ApplyOverridesJob::Run() const {
  if (!Validate()) return false;
  for (const CompiledOverride& o : overrides->overrides) {
    const double a = o.amount * override_ramp(o, frame);
    const double w = weights[o.target];
    double result = w;
    switch (o.mode) {
      case OverrideMode::kReplace:
        result = w + (o.value - w) * a;
        break;
      case OverrideMode::kAdd:
        result = w + a * o.value;
        break;
      case OverrideMode::kMultiply:
        result = w + (w * o.value - w) * a;
        break;
      case OverrideMode::kMute:
        result = w - w * a;
        break;
    }
    weights[o.target] = float(result);
  }
  return true;
}

}  // namespace oris::runtime
