// Internal to oris_gltf: names of the performance clip's layout (clip.h) that its writer and reader share.
#pragma once

#include <cstdio>
#include <string>

namespace oris::gltf::internal {

constexpr const char* kCorrectiveExtension = "ORIS_corrective_deltas";
// Portable weights are in [0, 1]; a reader allows float rounding of this much outside.
constexpr float kPortableWeightSlack = 1e-6f;

// The name of portable corrective target k (0: the offset, then the basis targets from 000).
inline std::string portable_target_name(size_t k) {
  if (k == 0) return "oris_corrective_offset";
  char name[48];
  std::snprintf(name, sizeof name, "oris_corrective_%03zu", k - 1);
  return name;
}

}  // namespace oris::gltf::internal
