// Applying compiled overrides (sdk/include/oris/runtime/apply_overrides_job.h).
#include "oris/runtime/apply_overrides_job.h"

#include <cmath>

namespace oris::runtime {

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
