// `eelab optimize` as a process (cli/optimize_command.cpp): exit codes, the problem document of
// a bad problem on stderr (exit 2), the output document on stdout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

Outcome run(const std::string& args, const std::string& input = "") {
  const fs::path dir = fs::temp_directory_path() / ("eelab-optimize-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "in") << input;
  const std::string cmd = std::string(EELAB_BINARY) + " optimize " + args + " <" + (dir / "in").string() + " >" +
                          (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err")};
  fs::remove_all(dir);
  return o;
}

const char* kSmall = R"({"base": {"snake": {"links": 4}, "stop": {"distance_m": 0.5}, "output": {"rate_hz": 0}},
  "vary": [{"path": "gait.alpha_deg", "min": 10, "max": 60}, {"path": "gait.omega_deg_s", "min": 30, "max": 210}],
  "objective": "cot", "constraints": [{"field": "mean_speed_m_s", "min": 0.15}], "max_evaluations": 30})";

}  // namespace

TEST(OptimizeCli, SmallProblemPrintsTheDocument) {
  const Outcome o = run("- --jobs 2", kSmall);
  ASSERT_EQ(o.code, 0) << o.err;
  const json out = json::parse(o.out);
  for (const char* k : {"best", "evaluations", "history", "optimizer", "problem", "summary", "version"})
    EXPECT_TRUE(out.contains(k)) << k;
  EXPECT_TRUE(out["best"]["meets_constraints"].get<bool>());
  EXPECT_NE(o.err.find("evaluations, best cot"), std::string::npos) << o.err;  // progress on stderr
  EXPECT_EQ(run("- --quiet", kSmall).err, "");
}

TEST(OptimizeCli, BadProblemIsAProblemDocumentAndExit2) {
  json bad = json::parse(kSmall);
  bad["vary"][0]["path"] = "gait.nope";
  bad["vary"][1]["min"] = 300;
  bad["objective"] = "speed";
  bad["max_evaluations"] = 1000000;
  const Outcome o = run("-", bad.dump());
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  const json p = json::parse(o.err);
  EXPECT_EQ(p["status"], 422);
  EXPECT_EQ(p["type"], "/problems/invalid-optimization");
  std::set<std::string> fields;
  for (const json& e : p["errors"]) {
    fields.insert(e["field"].get<std::string>());
    EXPECT_TRUE(e.contains("value") && e.contains("limit"));
  }
  EXPECT_EQ(fields, (std::set<std::string>{"vary[0].path", "vary[1].min", "objective", "max_evaluations"}));
  // Malformed JSON: 400; no file: a usage problem.
  EXPECT_EQ(run("-", "{").code, 2);
  EXPECT_EQ(json::parse(run("-", "{").err)["status"], 400);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("--help").code, 0);
}
