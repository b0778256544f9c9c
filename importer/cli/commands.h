// The `oris` subcommands (spec/cli.md). Each returns the process exit status: 0 success, 1 bad input,
// 2 bad usage. argv[0] is the subcommand's own last word; main() catches UsageError (2) and
// InputError (1).
#pragma once

namespace oris::cli {

int run_demo(int argc, char** argv);
int run_rig_from_obj(int argc, char** argv);
int run_rig_annotate(int argc, char** argv);
int run_rig_procedural(int argc, char** argv);
int run_rig_preview(int argc, char** argv);
int run_rig_creature(int argc, char** argv);
int run_synth(int argc, char** argv);
int run_calibrate(int argc, char** argv);
int run_solve(int argc, char** argv);
int run_merge(int argc, char** argv);
int run_eval(int argc, char** argv);
int run_eval_calibration(int argc, char** argv);  // `oris eval calibration`
int run_retarget(int argc, char** argv);
int run_bake(int argc, char** argv);
int run_render(int argc, char** argv);
int run_inspect(int argc, char** argv);

}  // namespace oris::cli
