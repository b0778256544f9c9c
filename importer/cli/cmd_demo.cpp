#include "commands.h"

namespace oris::cli {

int run_demo(int argc, char** argv) {
  return not_built(argc, argv, "oris demo", "oris demo", "issue 2 (in progress)");
}

}  // namespace oris::cli
