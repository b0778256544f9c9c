// `oris`: one executable with git-style subcommands (spec/cli.md).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "arg_parser.h"
#include "commands.h"
#include "interrupt.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace {

struct Subcommand {
  const char* group;  // "" or "rig"
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Subcommand kSubcommands[] = {
    {"", "demo", oris::cli::run_demo, "the whole pipeline on the built-in procedural rig"},
    {"rig", "from-obj", oris::cli::run_rig_from_obj, "an OBJ-per-shape rig to a glTF rig with morph targets"},
    {"rig", "annotate", oris::cli::run_rig_annotate, "write the rig description (markers, contours, corneas, ...)"},
    {"rig", "procedural", oris::cli::run_rig_procedural, "write the built-in procedural face rig as a glb"},
    {"rig", "preview", oris::cli::run_rig_preview, "render a rig description's annotation to a PNG"},
    {"rig", "creature", oris::cli::run_rig_creature, "a creature resculpted from the actor's mesh"},
    {"", "synth", oris::cli::run_synth, "render a ground-truth performance through helmet cameras"},
    {"", "calibrate", oris::cli::run_calibrate, "lens and helmet calibration from ChArUco or chessboard images (OpenCV)"},
    {"", "solve", oris::cli::run_solve, "the two-step solve; writes the performance clip"},
    {"", "merge", oris::cli::run_merge, "join solved chunks into one shot"},
    {"", "eval", oris::cli::run_eval, "vertex error per region in mm"},
    {"", "retarget", oris::cli::run_retarget, "transfer a clip onto a creature"},
    {"", "bake", oris::cli::run_bake, "every frame's mesh of a clip as a PC2 (exact or portable correctives)"},
    {"", "render", oris::cli::run_render, "a headless render of one frame"},
    {"", "inspect", oris::cli::run_inspect, "what a clip holds"},
};

void print_usage(FILE* out) {
  std::fprintf(out,
               "usage: oris <command> [options]    (oris <command> --help for each)\n\n"
               "oris turns captured facial performances into game-ready animation.\n\ncommands:\n");
  for (const Subcommand& s : kSubcommands) {
    std::string name = std::string(s.group) + (s.group[0] ? " " : "") + s.name;
    std::fprintf(out, "  %-16s %s\n", name.c_str(), s.summary);
  }
}

}  // namespace

int main(int argc, char** argv) {
  oris::cli::install_interrupt_handlers();  // a signal removes every temporary output file
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::printf("oris %s\n", ORIS_VERSION);
    return 0;
  }
  const bool grouped = std::strcmp(argv[1], "rig") == 0;
  if (grouped && (argc < 3 || std::strcmp(argv[2], "--help") == 0)) {
    std::fprintf(argc < 3 ? stderr : stdout, "usage: oris rig <from-obj|annotate|procedural|preview|creature> ...\n");
    return argc < 3 ? 2 : 0;
  }
  const char* group = grouped ? "rig" : "";
  const char* name = grouped ? argv[2] : argv[1];
  for (const Subcommand& s : kSubcommands) {
    if (std::strcmp(s.group, group) != 0 || std::strcmp(s.name, name) != 0) continue;
    const int offset = grouped ? 2 : 1;
    try {
      return s.run(argc - offset, argv + offset);
    } catch (const oris::cli::UsageError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    } catch (const oris::cli::Interrupted& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return e.exit_code();  // 128 + the signal, what shells report: 130 for SIGINT, 143 for SIGTERM
    } catch (const oris::importer::InputError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "error: out of memory\n");
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "oris: unknown command '%s%s%s' (oris --help lists them)\n", group, grouped ? " " : "", name);
  return 2;
}
