#include "overrides_warning.h"

#include <cstdio>

#include "oris/importer/formats/overrides_io.h"

using namespace oris::importer;

namespace oris::cli {

void warn_overrides_outside_clip(const Overrides& overrides, int first, int last, const std::string& overrides_path,
                                 const std::string& clip_path) {
  for (const std::string& where : overrides_outside_frames(overrides, first, last))
    std::fprintf(stderr, "warning: %s: %s: outside the clip's frames %d..%d (%s), so it has no effect\n",
                 overrides_path.c_str(), where.c_str(), first, last, clip_path.c_str());
}

}  // namespace oris::cli
