// The warning `oris bake` and `oris render` print for overrides that cannot touch the clip: a
// `frames` range entirely outside the clip's frames [first, last]. One stderr line per override,
// naming the overrides file, the JSON path and the clip's range; the run goes on (exit status unchanged).
#pragma once

#include <string>

#include "oris/importer/formats/overrides.h"

namespace oris::cli {

void warn_overrides_outside_clip(const Overrides& overrides, int first, int last, const std::string& overrides_path,
                                 const std::string& clip_path);

}  // namespace oris::cli
