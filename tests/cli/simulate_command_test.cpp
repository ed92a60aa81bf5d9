// `eelab simulate` as a process: exit codes, stdout/stderr documents (cli/simulate_command.cpp).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/process_outcome.hpp"

namespace fs = std::filesystem;
using eelab::test::Outcome;
using eelab::test::slurp;
using nlohmann::json;

namespace {

// Runs eelab with `args`, feeding `input` on stdin.
Outcome run(const std::string& args, const std::string& input = "") {
  const fs::path dir = fs::temp_directory_path() / ("eelab-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "in") << input;
  const std::string cmd = std::string(EELAB_BINARY) + " " + args + " <" + (dir / "in").string() + " >" +
                          (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err")};
  fs::remove_all(dir);
  return o;
}

void expect_problem(const Outcome& o, int http_status, const std::string& field = "") {
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(o.out.empty());
  json p;
  ASSERT_NO_THROW(p = json::parse(o.err)) << o.err;
  EXPECT_EQ(p["status"], http_status);
  EXPECT_TRUE(p.contains("type") && p.contains("title"));
  if (!field.empty()) {
    bool found = false;
    for (const auto& e : p["errors"]) found |= e["field"] == field;
    EXPECT_TRUE(found) << field << " not in " << o.err;
  }
}

}  // namespace

TEST(CliSimulate, RunsFromStdinAndPrintsOneResult) {
  const auto o = run("simulate -", R"({"snake": {"links": 3}, "stop": {"distance_m": 0.1}})");
  ASSERT_EQ(o.code, 0) << o.err;
  const json r = json::parse(o.out);
  EXPECT_EQ(r["status"], "completed");
  EXPECT_NEAR(r["distance_m"].get<double>(), 0.1, 1e-9);  // the stop event is located exactly
}

TEST(CliSimulate, SetOverridesAndSamplesCsv) {
  const fs::path csv = fs::temp_directory_path() / ("eelab-cli-samples-" + std::to_string(::getpid()) + ".csv");
  const auto o =
      run("simulate --preset rov --set thrust.tau[0]=4000 --set stop.distance_m=0.5 --samples " + csv.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const json r = json::parse(o.out);
  EXPECT_GT(r["per_dof_energy_j"][0].get<double>(), 0.0);
  const std::string text = slurp(csv);
  fs::remove(csv);
  EXPECT_EQ(text.rfind("t_s,", 0), 0u);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 2);
}

TEST(CliSimulate, PrintRequestShowsDefaults) {
  const auto o = run("simulate --preset snake --set gait.pattern=eel --print-request");
  ASSERT_EQ(o.code, 0) << o.err;
  const json r = json::parse(o.out);
  EXPECT_EQ(r["gait"]["pattern"], "eel");
  EXPECT_EQ(r["snake"]["links"], 10);
}

TEST(CliSimulate, EachClassOfBadInputExitsTwoWithAProblem) {
  expect_problem(run("simulate -", "{\"robot\": "), 400);                                       // malformed JSON
  expect_problem(run("simulate -", R"({"gait": {"alpha_deg": 500}})"), 422, "gait.alpha_deg");  // range
  expect_problem(run("simulate -", R"({"snake": {"links": "ten"}})"), 422, "snake.links");      // type
  expect_problem(run("simulate -", R"({"gait": {"alpah_deg": 30}})"), 422, "gait.alpah_deg");   // unknown field
  expect_problem(run("simulate -", R"({"robot": "rov", "gait": {}})"), 422, "gait");            // other robot's section
  expect_problem(run("simulate -", R"({"solver": {"rtol": 0}})"), 422, "solver.rtol");
  expect_problem(run("simulate -", R"({"stop": {"distance_m": -1}})"), 422, "stop.distance_m");
  expect_problem(run("simulate --preset snake --set gait.omega_deg_s=0"), 422, "gait.omega_deg_s");
  expect_problem(run("simulate /nonexistent/request.json"), 400);
  expect_problem(run("simulate --bogus"), 400);
  expect_problem(run("simulate"), 400);
  expect_problem(run("simulate --set novalue"), 400);
  expect_problem(run("simulate --preset snake --set thrust.tau[x]=1"), 400);
}

// Issue 11: input that used to throw past the CLI (std::terminate, exit by SIGABRT) is a problem.
TEST(CliSimulate, HostileInputIsAProblemNotAnAbort) {
  expect_problem(run("simulate -", "{\"tags\": [\"\xC3\x28\"]}"), 400);                           // invalid UTF-8
  expect_problem(run("simulate -", std::string(200000, '[') + std::string(200000, ']')), 400);    // depth
  expect_problem(run("simulate -", R"({"snake": {"kp": 1e400}})"), 400);                          // out of range
  expect_problem(run("simulate --preset snake --set 'gait.pattern=\xFF'"), 422, "gait.pattern");  // echoed bytes
  expect_problem(run("simulate --preset rov --set 'thrust.tau[200000000]=1'"), 400);              // index bound
}

// Files named on the command line that are no request file (api/input_file.hpp): a directory
// aborted the process (libstdc++'s filebuf threw through istreambuf_iterator), /dev/zero was read
// until memory ran out. Each is now the usage problem with the reason, for every command that
// reads one; the problem names the file and the reason (or the limit, 16777216 bytes).
TEST(CliSimulate, AFileThatIsNoRequestFileIsAProblemWithItsReason) {
  const std::string dir = fs::temp_directory_path().string();
  struct Case {
    std::string args, reason;
  };
  for (const Case& c :
       {Case{"simulate " + dir, "Is a directory"}, Case{"simulate /dev/zero", "longer than 16777216 bytes"},
        Case{"sweep " + dir + " links=2", "Is a directory"},
        Case{"sweep /dev/zero links=2", "longer than 16777216 bytes"},
        Case{"paper --out " + dir + "/eelab-never --grids " + dir, "Is a directory"},
        Case{"optimize /dev/zero", "longer than 16777216 bytes"}}) {
    SCOPED_TRACE(c.args);
    const Outcome o = run(c.args);
    expect_problem(o, 400);
    EXPECT_NE(o.err.find(c.reason), std::string::npos) << o.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/eelab-never"));  // refused before the output directory was made
}

// Outputs that cannot be written are refused before any run: a sweep's --out that is a directory
// (it aborted the process when the file was read to resume from), a paper's --out that is a file.
TEST(CliSimulate, AnOutputThatCannotBeWrittenIsRefusedFirst) {
  Outcome o = run("sweep --preset snake links=2 --out " + fs::temp_directory_path().string());
  expect_problem(o, 422, "out");
  o = run("paper --out /dev/null");
  expect_problem(o, 400);
  EXPECT_NE(o.err.find("cannot create the directory (Not a directory)"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("paper: full grids"), std::string::npos) << "the runs started: " << o.err;
}

TEST(CliSimulate, VersionAndHelp) {
  auto o = run("--version");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out.rfind("eelab ", 0), 0u);
  o = run("simulate --help");
  EXPECT_EQ(o.code, 0);
  for (const char* f : {"gait.alpha_deg", "thrust.tau", "stop.metric", "solver.method", "output.rate_hz"})
    EXPECT_NE(o.out.find(f), std::string::npos) << f;
}
