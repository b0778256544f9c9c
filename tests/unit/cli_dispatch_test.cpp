// The `oris` command's contract (spec/cli.md): --help everywhere, exit 2 on bad usage, and
// subcommands that are not built yet say so instead of pretending to work.
#include <gtest/gtest.h>

#include "run_oris.h"

namespace {

using oris::test::run_oris;

TEST(CliDispatch, TopLevelHelpListsTheSubcommandsOfTheContract) {
  const auto run = run_oris({"--help"});
  ASSERT_EQ(run.exit_code, 0);
  for (const char* name : {"demo", "rig from-obj", "rig annotate", "rig creature", "synth", "solve", "eval",
                           "retarget", "bake", "render", "inspect", "merge"})
    EXPECT_NE(run.out.find(name), std::string::npos) << name;
}

TEST(CliDispatch, NoArgumentsOrUnknownCommandIsBadUsage) {
  EXPECT_EQ(run_oris({}).exit_code, 2);
  const auto run = run_oris({"frobnicate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("frobnicate"), std::string::npos);
  EXPECT_EQ(run_oris({"rig"}).exit_code, 2);
  EXPECT_EQ(run_oris({"rig", "nope"}).exit_code, 2);
}

TEST(CliDispatch, EverySubcommandHasHelp) {
  for (std::vector<std::string> cmd : std::vector<std::vector<std::string>>{
           {"demo"}, {"rig", "from-obj"}, {"rig", "annotate"}, {"rig", "procedural"}, {"rig", "preview"},
           {"rig", "creature"}, {"synth"}, {"solve"}, {"merge"}, {"eval"}, {"retarget"}, {"bake"}, {"render"},
           {"inspect"}}) {
    cmd.push_back("--help");
    const auto run = run_oris(cmd);
    EXPECT_EQ(run.exit_code, 0) << cmd[0];
    EXPECT_NE(run.out.find("usage: oris"), std::string::npos) << cmd[0] << ": " << run.out;
  }
}

// `oris retarget` and `oris render` without arguments are bad usage naming what is missing, not "not
// built yet".
TEST(CliDispatch, FormerlyUnbuiltSubcommandsAskForTheirArguments) {
  for (std::vector<std::string> cmd : std::vector<std::vector<std::string>>{{"retarget"}, {"render"}}) {
    const auto run = run_oris(cmd);
    EXPECT_EQ(run.exit_code, 2) << cmd[0];
    EXPECT_EQ(run.err.find("not built yet"), std::string::npos) << cmd[0] << ": " << run.err;
    EXPECT_NE(run.err.find("missing"), std::string::npos) << cmd[0] << ": " << run.err;
  }
}

TEST(CliDispatch, AnnotateRejectsAnUnknownPreset) {
  const auto run = run_oris({"rig", "annotate", "x.glb", "--preset", "dragon", "--out", "x.rig.json"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("dragon"), std::string::npos);
}

TEST(CliDispatch, AnnotateOfAMissingRigExitsOneNamingIt) {
  const auto run = run_oris({"rig", "annotate", "/nonexistent/x.glb", "--preset", "ict", "--out", "x.rig.json"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent/x.glb"), std::string::npos) << run.err;
}

}  // namespace
