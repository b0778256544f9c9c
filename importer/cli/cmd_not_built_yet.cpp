// Subcommands of spec/cli.md that later issues build. Each says so and exits 2.
#include "commands.h"

namespace oris::cli {

int run_retarget(int argc, char** argv) {
  return not_built(argc, argv, "oris retarget",
                   "oris retarget --clip ACTOR.glb --creature CREATURE.glb --out OUT.glb [--lip-threshold D]",
                   "issue 7 (retargeting)");
}
int run_render(int argc, char** argv) {
  return not_built(argc, argv, "oris render",
                   "oris render CLIP.glb --frame N --out IMG.png [--node ...] [--camera ...] [--size WxH]",
                   "issue 5 (the performance clip)");
}

}  // namespace oris::cli
