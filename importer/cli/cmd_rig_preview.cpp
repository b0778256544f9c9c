#include "commands.h"

namespace oris::cli {

int run_rig_preview(int argc, char** argv) {
  return not_built(argc, argv, "oris rig preview", "oris rig preview", "issue 2 (in progress)");
}

}  // namespace oris::cli
