// Scripted input for oris-viewer (`--script FILE`): one command a line, run one a frame in the real
// window (or all before a --screenshot), each calling the ViewerState function its widget calls.
// Blank lines and lines starting with # are skipped. With no clip open only open, wait, screenshot and
// quit run. Errors: InputError naming the file and line. The commands: above read_script.
#pragma once

#include <string>
#include <vector>

#include "viewer_state.h"

namespace oris::viewer {

struct ScriptCommand {
  int line = 0;                    // 1-based line in the file
  std::vector<std::string> words;  // the command and its arguments
};

// Reads and checks the script (known commands, argument counts and numbers). Throws InputError naming
// the file and line. The commands:
//   scrub N | play | pause | loop on|off | speed X
//   select TARGET | filter TEXT
//   set-override TARGET replace|add|multiply VALUE [BLEND]
//   override-range TARGET FIRST LAST [FADE_IN FADE_OUT] | mute TARGET | unmute TARGET
//   solo TARGET | unsolo TARGET | mirror TARGET | reset TARGET | reset-all
//   corrective on|off | corrective-amount X
//   view actor|creature|both | wireframe on|off | orbit DYAW DPITCH | zoom FACTOR | pan DX DY
//   qa-camera NAME (the Solver QA view's helmet camera)
//   save O.json | load O.json
//   open CLIP.glb (as the "Open clip" button: replaces the clip, the edits reset; a file that does not
//     load is shown as an error and the script goes on; the program runs it, not run_script_command)
//   wait N (frames) | screenshot OUT.png (the window, as shown) | quit
std::vector<ScriptCommand> read_script(const std::string& path);

// What the program must do after a command the state cannot run itself.
struct ScriptEffect {
  bool quit = false;
  int wait_frames = 0;
  std::string screenshot;  // a PNG path to write the window to
  std::string qa_camera;   // a helmet camera for the Solver QA view (the program checks the name)
};

// Runs one command on `state`. Throws InputError naming `path` and the line when the state refuses it
// (an unknown target, a file that does not load).
ScriptEffect run_script_command(ViewerState& state, const ScriptCommand& command, const std::string& path);

}  // namespace oris::viewer
