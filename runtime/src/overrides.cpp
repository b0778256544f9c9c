// The overrides' mode names (sdk/include/oris/overrides.h).
#include "oris/overrides.h"

namespace oris {

const char* override_mode_name(OverrideMode mode) {
  switch (mode) {
    case OverrideMode::kReplace:
      return "replace";
    case OverrideMode::kAdd:
      return "add";
    case OverrideMode::kMultiply:
      return "multiply";
    case OverrideMode::kMute:
      return "mute";
  }
  return "?";
}

}  // namespace oris
