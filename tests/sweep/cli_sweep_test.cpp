// `eelab sweep` as a user runs it: bad axes are problem documents (exit 2) naming the field,
// a sweep writes one row per point, and a rerun with the same --out runs nothing.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sweep/row_io.hpp"

#include "tests/support/process_outcome.hpp"

namespace fs = std::filesystem;
using eelab::test::slurp;
using nlohmann::json;

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("eelab_cli_sweep_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

// Runs `eelab ARGS` through the shell; stdout and stderr to files.
Result run_eelab(const std::string& args) {
  const fs::path out = scratch("stdout"), err = scratch("stderr");
  const std::string cmd =
      std::string("'") + EELAB_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

const char* kFast = "--set solver.rtol=1e-5 --set solver.atol=1e-5 --set output.rate_hz=0 --quiet";

// Removes the scratch directory after the tests of this process.
class Cleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(scratch("x").parent_path()); }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

}  // namespace

TEST(CliSweep, BadRangeIsAProblemDocument) {
  const Result r = run_eelab("sweep --preset snake 'gait.alpha_deg=10:90:0'");
  EXPECT_EQ(r.code, 2);
  const json p = json::parse(r.err);
  EXPECT_EQ(p["status"], 422);
  EXPECT_EQ(p["errors"][0]["field"], "gait.alpha_deg");
}

TEST(CliSweep, InvalidGridValueFailsBeforeRunning) {
  const fs::path out = scratch("never.csv");
  fs::remove(out);
  const Result r = run_eelab("sweep --preset snake 'links=5,10' 'gait.alpha_deg=30,200' --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 2);
  const json p = json::parse(r.err);
  EXPECT_EQ(p["errors"][0]["field"], "gait.alpha_deg");
  EXPECT_EQ(p["errors"][0]["value"], 200);
  EXPECT_FALSE(fs::exists(out));  // nothing ran, nothing written
}

TEST(CliSweep, UnknownFieldFailsNamingIt) {
  const Result r = run_eelab("sweep --preset snake 'gait.alpah_deg=10,20'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.err)["errors"][0]["field"], "gait.alpah_deg");
}

TEST(CliSweep, WritesRowsAndResumes) {
  const fs::path out = scratch("rows.csv");
  fs::remove(out);
  const std::string args = "sweep --preset snake 'links=3,4' 'gait.pattern=lateral,eel' " + std::string(kFast) +
                           " --out '" + out.string() + "'";
  Result r = run_eelab(args);
  ASSERT_EQ(r.code, 0) << r.err;
  auto records = eelab::sweep::parse_csv(slurp(out));
  ASSERT_EQ(records.size(), 5u);  // header + 4 rows
  EXPECT_EQ(records[0], eelab::sweep::csv_header({"links", "gait.pattern"}));
  for (std::size_t i = 1; i < records.size(); ++i) EXPECT_EQ(records[i][3], "completed");
  const std::string before = slurp(out);
  r = run_eelab(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(out), before);  // every row was there: nothing ran, nothing appended
  // A different grid in the same file is refused rather than mixed in.
  r = run_eelab("sweep --preset snake 'links=3,4' " + std::string(kFast) + " --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos);
  fs::remove(out);
}

TEST(CliSweep, SweepFileAndJsonLines) {
  const fs::path file = scratch("sweep.json"), out = scratch("rows.jsonl");
  fs::remove(out);
  std::ofstream(file) << R"({"base": {"robot": "snake", "snake": {"links": 3},
                                "solver": {"rtol": 1e-5, "atol": 1e-5}, "output": {"rate_hz": 0}},
                       "axes": [{"path": "gait.omega_deg_s", "range": {"from": 60, "to": 120, "count": 3}}]})";
  const Result r = run_eelab("sweep '" + file.string() + "' --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(slurp(out));
  std::string line;
  std::set<double> omegas;
  while (std::getline(lines, line)) {
    const json j = json::parse(line);
    EXPECT_EQ(j["status"], "completed");
    omegas.insert(j["axes"]["gait.omega_deg_s"].get<double>());
  }
  EXPECT_EQ(omegas, (std::set<double>{60, 90, 120}));
}
