#include "commands.h"

namespace oris::cli {

int run_rig_procedural(int argc, char** argv) {
  return not_built(argc, argv, "oris rig procedural", "oris rig procedural", "issue 2 (in progress)");
}

}  // namespace oris::cli
