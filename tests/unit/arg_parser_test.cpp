#include "arg_parser.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using oris::cli::ArgParser;
using oris::cli::UsageError;

// argv from strings; argv[0] is the subcommand's name.
struct Argv {
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& s : args) ptrs.push_back(s.data());
  }
  int argc() { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> args;
  std::vector<char*> ptrs;
};

ArgParser make_parser() {
  ArgParser p("oris test", "a test command");
  p.positional("RIG", "the rig");
  p.option("out", "FILE", "where", true);
  p.option("noise-px", "S", "noise", false, "0.3");
  p.flag("quiet", "no progress");
  return p;
}

TEST(ArgParser, ParsesPositionalsOptionsFlagsAndDefaults) {
  ArgParser p = make_parser();
  Argv a({"test", "rig.glb", "--out", "x.json", "--quiet"});
  ASSERT_TRUE(p.parse(a.argc(), a.argv()));
  EXPECT_EQ(p.get("RIG"), "rig.glb");
  EXPECT_EQ(p.get("out"), "x.json");
  EXPECT_TRUE(p.has("quiet"));
  EXPECT_DOUBLE_EQ(p.get_double("noise-px"), 0.3);
}

TEST(ArgParser, AcceptsEqualsForm) {
  ArgParser p = make_parser();
  Argv a({"test", "rig.glb", "--out=y.json", "--noise-px=1.5"});
  ASSERT_TRUE(p.parse(a.argc(), a.argv()));
  EXPECT_EQ(p.get("out"), "y.json");
  EXPECT_DOUBLE_EQ(p.get_double("noise-px"), 1.5);
  EXPECT_FALSE(p.has("quiet"));
}

TEST(ArgParser, RejectsBadUsage) {
  {
    ArgParser p = make_parser();
    Argv a({"test", "rig.glb"});
    EXPECT_THROW(p.parse(a.argc(), a.argv()), UsageError);  // missing --out
  }
  {
    ArgParser p = make_parser();
    Argv a({"test", "rig.glb", "--out", "x", "--bogus"});
    EXPECT_THROW(p.parse(a.argc(), a.argv()), UsageError);
  }
  {
    ArgParser p = make_parser();
    Argv a({"test", "--out", "x"});
    EXPECT_THROW(p.parse(a.argc(), a.argv()), UsageError);  // missing RIG
  }
  {
    ArgParser p = make_parser();
    Argv a({"test", "rig.glb", "--out", "x", "extra"});
    EXPECT_THROW(p.parse(a.argc(), a.argv()), UsageError);
  }
  {
    ArgParser p = make_parser();
    Argv a({"test", "rig.glb", "--out", "x", "--noise-px", "abc"});
    ASSERT_TRUE(p.parse(a.argc(), a.argv()));
    EXPECT_THROW(p.get_double("noise-px"), UsageError);
  }
}

TEST(ArgParser, HelpListsEveryOption) {
  ArgParser p = make_parser();
  const std::string h = p.help();
  EXPECT_NE(h.find("--out FILE"), std::string::npos);
  EXPECT_NE(h.find("--noise-px S"), std::string::npos);
  EXPECT_NE(h.find("(default 0.3)"), std::string::npos);
  EXPECT_NE(h.find("--quiet"), std::string::npos);
  Argv a({"test", "--help"});
  testing::internal::CaptureStdout();
  EXPECT_FALSE(p.parse(a.argc(), a.argv()));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), h);
}

}  // namespace
