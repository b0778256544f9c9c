// Mirroring overrides between the face's sides (sdk/include/oris/runtime/mirror_overrides.h).
#include "oris/runtime/mirror_overrides.h"

#include <algorithm>

namespace oris::runtime {

std::string mirrored_target_name(const std::string& target) {
  const size_t n = target.size();
  if (n < 2 || target[n - 2] != '_') return target;
  const char side = target[n - 1];
  if (side != 'L' && side != 'R') return target;
  std::string mirrored = target;
  mirrored[n - 1] = side == 'L' ? 'R' : 'L';
  return mirrored;
}

WeightOverride mirrored(const WeightOverride& o) {
  WeightOverride m = o;
  m.target = mirrored_target_name(o.target);
  return m;
}

OverrideLayer mirror_layer(const OverrideLayer& layer) {
  OverrideLayer m = layer;
  for (WeightOverride& o : m.overrides) o.target = mirrored_target_name(o.target);
  return m;
}

OverrideLayer symmetrize_layer(const OverrideLayer& layer) {
  OverrideLayer s = layer;
  s.overrides.clear();
  const auto overridden = [&](const std::string& target) {
    return std::any_of(layer.overrides.begin(), layer.overrides.end(),
                       [&](const WeightOverride& o) { return o.target == target; });
  };
  for (const WeightOverride& o : layer.overrides) {
    s.overrides.push_back(o);
    const std::string other = mirrored_target_name(o.target);
    if (other != o.target && !overridden(other)) s.overrides.push_back(mirrored(o));
  }
  return s;
}

}  // namespace oris::runtime
