// serve and optimize as programs of their own beside eelab (cli/sibling_program.hpp): eelab links
// none of their libraries (OpenSSL, pagmo's NLopt and TBB), `eelab serve` and `eelab optimize`
// run eelab-serve and eelab-optimize with the arguments and exit codes they had, in the same
// process, and a copy of eelab without them names the file it looked for. Runs the real binaries
// and copies of eelab in a temporary directory.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/process_outcome.hpp"

namespace fs = std::filesystem;
using eelab::test::Outcome;
using eelab::test::slurp;

namespace {

std::string needed_libraries(const std::string& binary) {
  FILE* p = ::popen(("readelf -d " + binary).c_str(), "r");
  if (!p) return "";
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  return ::pclose(p) == 0 ? text : "";
}

// Not yet exited. The server is no child of the test (the shell that started it is gone), so once
// it exits it may stay a zombie ("Z" in /proc/<pid>/stat) until a reaper collects it: in the fresh
// root's namespace nobody does.
bool running(pid_t pid) {
  const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

class SiblingProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eelab-sibling-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& command_line) {
    const std::string cmd = command_line + " </dev/null >" + (dir_ / "out").string() + " 2>" + (dir_ / "err").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "out"), slurp(dir_ / "err")};
  }
  fs::path dir_;
};

}  // namespace

TEST_F(SiblingProgram, EelabLinksNoneOfTheLibrariesOfServeAndOptimize) {
  const std::string eelab = needed_libraries(EELAB_BINARY);
  ASSERT_NE(eelab.find("(NEEDED)"), std::string::npos) << eelab;
  for (const char* lib : {"libssl", "libcrypto", "libtbb", "libnlopt"})
    EXPECT_EQ(eelab.find(lib), std::string::npos) << lib << " in\n" << eelab;
  // The programs do link them: the libraries moved, they were not lost.
  EXPECT_NE(needed_libraries(EELAB_SERVE_BINARY).find("libssl"), std::string::npos);
  EXPECT_NE(needed_libraries(EELAB_OPTIMIZE_BINARY).find("libnlopt"), std::string::npos);
}

TEST_F(SiblingProgram, ServeAndOptimizeRunTheirProgramsWithTheArguments) {
  const auto serve = run(std::string(EELAB_BINARY) + " serve --help");
  EXPECT_EQ(serve.code, 0) << serve.err;
  EXPECT_EQ(serve.out.rfind("Usage: eelab serve", 0), 0u) << serve.out;
  const auto optimize = run(std::string(EELAB_BINARY) + " optimize --help");
  EXPECT_EQ(optimize.code, 0) << optimize.err;
  EXPECT_EQ(optimize.out.rfind("Usage: eelab optimize", 0), 0u) << optimize.out;
  // An argument after the command reaches the program, and its exit code and problem document
  // come back.
  const auto bad = run(std::string(EELAB_BINARY) + " serve --port 99999999");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("99999999"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("\"status\": 400"), std::string::npos) << bad.err;
}

TEST_F(SiblingProgram, TheServerRunsInTheSameProcessUnderTheCommandsName) {
  // execv: the process that ran `eelab serve` (a shell's, whose $$ is written first) becomes
  // eelab-serve, and `ps` shows "<eelab> serve ..." as before. A server on an ephemeral loopback
  // port, stopped with SIGTERM.
  const fs::path pidfile = dir_ / "pid";
  std::ofstream(dir_ / "serve.sh") << "echo $$ > " << pidfile.string() << ".tmp && mv " << pidfile.string() << ".tmp "
                                   << pidfile.string() << "\nexec " << EELAB_BINARY
                                   << " serve --host 127.0.0.1 --port 0 --db " << (dir_ / "runs.db").string()
                                   << " --workers 1\n";
  ASSERT_EQ(
      std::system(
          ("sh " + (dir_ / "serve.sh").string() + " >" + (dir_ / "serve.out").string() + " 2>&1 </dev/null &").c_str()),
      0);
  pid_t pid = 0;
  std::string exe, cmdline;
  for (int i = 0; i < 200 && exe.find("eelab-serve") == std::string::npos; ++i) {  // up to 10 s
    ::usleep(50 * 1000);
    if (pid == 0 && fs::exists(pidfile)) pid = static_cast<pid_t>(std::stol(slurp(pidfile)));
    if (pid == 0) continue;
    std::error_code ec;
    exe = fs::read_symlink("/proc/" + std::to_string(pid) + "/exe", ec).string();
    cmdline = slurp("/proc/" + std::to_string(pid) + "/cmdline");
  }
  ASSERT_GT(pid, 0);
  EXPECT_EQ(fs::path(exe).filename(), "eelab-serve") << exe;
  EXPECT_EQ(cmdline.substr(0, cmdline.find('\0')), std::string(EELAB_BINARY) + " serve") << cmdline;
  EXPECT_NE(cmdline.find("--port"), std::string::npos) << cmdline;
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  for (int i = 0; i < 200 && running(pid); ++i) ::usleep(50 * 1000);
  EXPECT_FALSE(running(pid)) << "the server did not stop on SIGTERM: " << slurp(dir_ / "serve.out");
}

TEST_F(SiblingProgram, ACopyOfEelabAloneNamesTheProgramItLookedFor) {
  const fs::path copy = dir_ / "eelab";
  fs::copy_file(EELAB_BINARY, copy);
  EXPECT_EQ(run(copy.string() + " --version").code, 0);  // eelab's own commands need nothing beside it
  const auto o = run(copy.string() + " serve --help");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("`eelab serve` is the program " + (dir_ / "eelab-serve").string() + ", which cannot be run"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("No such file or directory"), std::string::npos) << o.err;  // strerror(ENOENT)
  EXPECT_TRUE(o.out.empty()) << o.out;
}

TEST_F(SiblingProgram, ASymbolicLinkToEelabFindsTheProgramsBesideItsTarget) {
  // docker/Dockerfile's layout: /usr/local/bin/eelab -> /usr/local/lib/eelab/eelab.
  const fs::path link = dir_ / "eelab";
  fs::create_symlink(fs::absolute(EELAB_BINARY), link);
  const auto o = run(link.string() + " optimize --help");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("Usage: eelab optimize", 0), 0u) << o.out;
}
