#include "commands.h"

namespace oris::cli {

int run_rig_annotate(int argc, char** argv) {
  return not_built(argc, argv, "oris rig annotate", "oris rig annotate", "issue 2 (in progress)");
}

}  // namespace oris::cli
