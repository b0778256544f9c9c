// `oris solve` interrupted or out of disk (spec/cli.md): SIGINT (or SIGTERM) in the middle of a
// solve exits 130 (143), says which frame was the last one solved and leaves no output and no temporary file;
// a disk that fills (a file-size limit, RLIMIT_FSIZE) is a clear error (exit 1) naming the file, and
// also leaves nothing behind; a capture claiming 10^9 frames is refused before anything is allocated.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "procedural_shot.h"
#include "run_oris.h"

namespace {

namespace fs = std::filesystem;

// The shot every test solves: 60 frames, so a signal sent at 10% arrives well before the end.
const oris::test::ProceduralShot& shot() {
  static const oris::test::ProceduralShot k = oris::test::make_procedural_shot("cli_interrupt", 60, 1, 30.0);
  return k;
}

struct Child {
  pid_t pid = -1;
  int err_fd = -1;  // the read end of the child's stderr
};

// Starts `oris ARGS...` with stderr on a pipe; `file_size_limit` (bytes, 0: none) sets RLIMIT_FSIZE in
// the child and ignores SIGXFSZ, so writes past it fail with EFBIG as on a full disk.
Child spawn_oris(const std::vector<std::string>& args, rlim_t file_size_limit = 0) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  std::vector<std::string> all{oris::test::oris_exe()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    if (file_size_limit > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{file_size_limit, file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

// Reads the child's stderr until `needle` shows up (true) or the pipe closes (false); `text` gets
// everything read.
bool read_until(int fd, const std::string& needle, std::string& text) {
  char buffer[4096];
  while (text.find(needle) == std::string::npos) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    text.append(buffer, static_cast<size_t>(n));
  }
  return true;
}

// Reads the rest of the child's stderr, until it exits.
void read_all(int fd, std::string& text) {
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<size_t>(n));
  ::close(fd);
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

std::vector<std::string> solve_args(const fs::path& out) {
  return {"solve", "--rig", shot().rig.string(), "--capture", shot().capture.string(), "--out",
          (out / "clip.glb").string(), "--pc2", (out / "solved.pc2").string(), "--weights-csv",
          (out / "weights.csv").string(), "--report", (out / "report.json").string(), "--threads", "1"};
}

void expect_interrupt_leaves_nothing(int signal_number, const char* signal_name, int exit_code) {
  const fs::path out = oris::test::fresh_temp_dir(std::string("cli_interrupt_out_") + signal_name);
  Child child = spawn_oris(solve_args(out));
  ASSERT_GT(child.pid, 0);
  std::string err;
  // The plain progress lines (stderr is not a terminal): "solve: 6/60 (10%) 0.4s".
  const bool started = read_until(child.err_fd, "(10%)", err);
  ASSERT_TRUE(started) << "the solve ended before 10%: " << err;
  ::kill(child.pid, signal_number);
  read_all(child.err_fd, err);
  EXPECT_EQ(wait_exit_code(child.pid), exit_code) << err;
  EXPECT_NE(err.find(std::string("oris solve: interrupted by ") + signal_name), std::string::npos) << err;
  EXPECT_NE(err.find("the last frame solved was "), std::string::npos) << err;
  EXPECT_NE(err.find("nothing was written"), std::string::npos) << err;
  EXPECT_EQ(err.find("(100%)"), std::string::npos) << "the solve finished before the signal arrived: " << err;
  EXPECT_TRUE(files_in(out).empty()) << "left behind: " << ::testing::PrintToString(files_in(out));
}

TEST(CliInterrupt, SigintMidSolveExits130AndLeavesNoOutput) {
  expect_interrupt_leaves_nothing(SIGINT, "SIGINT", 130);
}

// 128 + 15, what shells expect of a command SIGTERM ended.
TEST(CliInterrupt, SigtermMidSolveExits143AndLeavesNoOutput) {
  expect_interrupt_leaves_nothing(SIGTERM, "SIGTERM", 143);
}

// A second Ctrl-C does not wait for the solve to reach its next frame, and does not skip the cleanup
// either: the handler removes every temporary file itself (the spill of the correctives, the PC2 being
// written) and exits 130. Before, the first signal restored the default action and the second killed
// the process with its temporary files left behind.
TEST(CliInterrupt, SecondSigintCleansUpAndExits130) {
  const fs::path out = oris::test::fresh_temp_dir("cli_interrupt_twice");
  Child child = spawn_oris(solve_args(out));
  ASSERT_GT(child.pid, 0);
  std::string err;
  ASSERT_TRUE(read_until(child.err_fd, "(10%)", err)) << "the solve ended before 10%: " << err;
  ASSERT_FALSE(files_in(out).empty()) << "no temporary file yet, so the test would prove nothing";
  ::kill(child.pid, SIGINT);
  ::usleep(200);
  ::kill(child.pid, SIGINT);
  read_all(child.err_fd, err);
  EXPECT_EQ(wait_exit_code(child.pid), 130) << err;
  EXPECT_NE(err.find("interrupted by SIGINT"), std::string::npos) << err;
  EXPECT_NE(err.find("nothing was written"), std::string::npos) << err;
  EXPECT_TRUE(files_in(out).empty()) << "left behind: " << ::testing::PrintToString(files_in(out));
}

TEST(CliInterrupt, FullDiskIsAClearErrorAndLeavesNoOutput) {
  const fs::path out = oris::test::fresh_temp_dir("cli_interrupt_full_disk");
  // 8,024 vertices x 12 bytes = 96 KB per PC2 frame: a 300 KB limit fills on the fourth frame.
  Child child = spawn_oris(solve_args(out), 300 * 1024);
  ASSERT_GT(child.pid, 0);
  std::string err;
  read_all(child.err_fd, err);
  EXPECT_EQ(wait_exit_code(child.pid), 1) << err;
  EXPECT_NE(err.find((out / "solved.pc2").string()), std::string::npos) << err;
  EXPECT_NE(err.find("could not be written"), std::string::npos) << err;
  EXPECT_TRUE(files_in(out).empty()) << "left behind: " << ::testing::PrintToString(files_in(out));
}

TEST(CliInterrupt, UnwritableOutputFolderIsAClearError) {
  const fs::path out = oris::test::fresh_temp_dir("cli_interrupt_unwritable") / "no" / "such" / "folder";
  const auto run = oris::test::run_oris(solve_args(out));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(out.string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliInterrupt, HostileFrameCountIsRefusedBeforeAllocating) {
  const fs::path out = oris::test::fresh_temp_dir("cli_interrupt_hostile");
  nlohmann::json capture = nlohmann::json::parse(oris::test::slurp(shot().capture));
  capture["frame_count"] = 1000000000;  // 10^9 frames: about 1 TB of weights and correctives
  capture["frames"] = nlohmann::json::array({capture["frames"][0]});
  const fs::path hostile = out / "hostile.capture.json";
  std::ofstream(hostile) << capture.dump();
  const auto run = oris::test::run_oris({"solve", "--rig", shot().rig.string(), "--capture", hostile.string(), "--out",
                                         (out / "clip.glb").string(), "--pc2", (out / "solved.pc2").string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(hostile.string()), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("frame_count"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("1000000000 frames need"), std::string::npos) << run.err;
  EXPECT_EQ(files_in(out), std::vector<std::string>{"hostile.capture.json"});
}

}  // namespace
