#include "commands.h"

namespace oris::cli {

int run_rig_from_obj(int argc, char** argv) {
  return not_built(argc, argv, "oris rig from-obj", "oris rig from obj", "issue 2 (in progress)");
}

}  // namespace oris::cli
