// `eelab paper --quick`: the report's structure, and its tables coming from this run's CSVs.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sweep/row_io.hpp"

#include "tests/support/process_outcome.hpp"

namespace fs = std::filesystem;
using eelab::test::slurp;

namespace {

class PaperQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("eelab_paper_quick_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const std::string cmd = std::string("'") + EELAB_BINARY + "' paper --quick --quiet --out '" + dir_.string() + "'";
    const int status = std::system(cmd.c_str());
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    report_ = slurp(dir_ / "report.md");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Records of a study CSV as maps column → cell.
  static std::vector<std::map<std::string, std::string>> rows(const std::string& file) {
    const auto records = eelab::sweep::parse_csv(slurp(dir_ / file));
    std::vector<std::map<std::string, std::string>> out;
    for (std::size_t r = 1; r < records.size(); ++r) {
      std::map<std::string, std::string> m;
      for (std::size_t c = 0; c < records[0].size(); ++c) m[records[0][c]] = records[r][c];
      out.push_back(m);
    }
    return out;
  }
  // The cells of the report's table row that starts with `prefix`, after the next `heading`.
  static std::vector<std::string> table_row(const std::string& heading, const std::string& prefix) {
    const auto h = report_.find(heading);
    if (h == std::string::npos) return {};
    const auto at = report_.find("\n" + prefix, h);
    if (at == std::string::npos) return {};
    const std::string line = report_.substr(at + 1, report_.find('\n', at + 1) - at - 1);
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) {
      const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      if (a != std::string::npos) cells.push_back(cell.substr(a, b - a + 1));
    }
    return cells;
  }

  static inline fs::path dir_;
  static inline int code_ = -1;
  static inline std::string report_;
};

}  // namespace

// One test (ctest runs each test in its own process, and each would rerun `eelab paper`).
TEST_F(PaperQuick, WritesTheReportAndCsvsFromThisRun) {
  ASSERT_EQ(code_, 0);
  for (const char* f :
       {"report.md", "report.json", "rov_paper_grid.csv", "rov_fine_grid.csv", "snake_lateral.csv", "snake_eel.csv"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  EXPECT_EQ(rows("rov_paper_grid.csv").size(), 4u);
  EXPECT_EQ(rows("rov_fine_grid.csv").size(), 7u);
  EXPECT_EQ(rows("snake_lateral.csv").size(), 36u);
  EXPECT_EQ(rows("snake_eel.csv").size(), 36u);

  // The report's structure.
  for (const char* s : {"> **Quick mode**", "## Run", "| eelab version | 0.", "| solver | radau", "| wall time |",
                        "## ROV (Fig. 2, sect. 5.3)", "### Against the paper's printed values", "paper/physical factor",
                        "### Fine grid", "## Snake robot (Figs. 3-6, Tables 2-3)", "**The grids are inferred",
                        "### Table 2 — lateral undulation", "### Table 3 — eel-like motion",
                        "## The paper's claims, checked on this run", "### What changes with the ROV's reading",
                        "## Summary of verdicts", "## Files"})
    EXPECT_NE(report_.find(s), std::string::npos) << s;
  for (const char* c : {"### (1)", "### (2)", "### (3)", "### (4)", "### (5)"}) {
    const auto at = report_.find(c);
    ASSERT_NE(at, std::string::npos) << c;
    const auto next = report_.find("\n### ", at + 1);
    const std::string section = report_.substr(at, next - at);
    EXPECT_TRUE(section.find("**PASS**") != std::string::npos || section.find("**FAIL**") != std::string::npos) << c;
  }
  // Claims (3) and (5) are judged twice, against the printed and the physical ROV values.
  const std::regex twice(R"(\| \((3|5)\) [^\n]*— (printed|physical) ROV values \| \*\*(PASS|FAIL)\*\* \|)");
  EXPECT_EQ(std::distance(std::sregex_iterator(report_.begin(), report_.end(), twice), std::sregex_iterator()), 4);

  // The tables come from this run. Table 2, n = 5, (a): max and min Es must be the extremes of the CSV's rows for that
  // group (5 significant digits in the report).
  const auto cells = table_row("### Table 2", "| 5 | 3a/4a |");
  ASSERT_EQ(cells.size(), 14u);
  double mx = -1, mn = 1e300;
  for (const auto& r : rows("snake_lateral.csv")) {
    if (r.at("links") != "5" || r.at("subfigure") != "a" || r.at("status") != "completed") continue;
    const double e = std::stod(r.at("energy_j"));
    mx = std::max(mx, e);
    mn = std::min(mn, e);
  }
  ASSERT_GT(mx, 0);
  EXPECT_NEAR(std::stod(cells[3]), mx, 5e-5 * mx);
  EXPECT_NEAR(std::stod(cells[6]), mn, 5e-5 * mn);
  EXPECT_EQ(cells[2], "1.1967");  // the paper's value, from the data file
  // The ROV's paper-grid row at 2000 N against its CSV row.
  const auto rov = table_row("### The paper's grid", "| 2000 |");
  ASSERT_EQ(rov.size(), 5u);
  for (const auto& r : rows("rov_paper_grid.csv"))
    if (r.at("thrust.tau[0]") == "2000") {
      EXPECT_NEAR(std::stod(rov[3]), std::stod(r.at("energy_j")), 1e-5 * std::stod(r.at("energy_j")));
      EXPECT_NEAR(std::stod(rov[1]), std::stod(r.at("time_s")), 1e-3);
    }

  // report.json: the same run as data. Every table entry of eelab is the exact extreme (CSV cells
  // read back to the same double) of its group's rows; every claim's verdict is the markdown's.
  const auto doc = nlohmann::json::parse(slurp(dir_ / "report.json"));
  EXPECT_TRUE(doc.at("quick").get<bool>());
  EXPECT_EQ(doc.at("runs").get<int>(), 83);
  EXPECT_EQ(doc.at("rov").at("paper_grid").size(), 4u);
  EXPECT_EQ(doc.at("rov").at("fine_grid").size(), 7u);
  EXPECT_EQ(doc.at("snake_runs").size(), 72u);
  ASSERT_EQ(doc.at("tables").size(), 18u);  // 2 patterns × 3 n × 3 sub-figures
  for (const auto& t : doc.at("tables")) {
    const std::string pattern = t.at("pattern");
    const std::string file = "snake_" + pattern + ".csv";
    double emax = -1e300, emin = 1e300, cmax = -1e300, cmin = 1e300;
    for (const auto& r : rows(file)) {
      if (r.at("links") != std::to_string(t.at("links").get<int>()) ||
          r.at("subfigure") != t.at("subfigure").get<std::string>() || r.at("status") != "completed")
        continue;
      emax = std::max(emax, std::stod(r.at("energy_j")));
      emin = std::min(emin, std::stod(r.at("energy_j")));
      cmax = std::max(cmax, std::stod(r.at("cot")));
      cmin = std::min(cmin, std::stod(r.at("cot")));
    }
    EXPECT_EQ(t.at("table").get<int>(), pattern == "lateral" ? 2 : 3);
    EXPECT_EQ(t.at("eelab").at("max_es_j").get<double>(), emax) << t.dump();
    EXPECT_EQ(t.at("eelab").at("min_es_j").get<double>(), emin) << t.dump();
    EXPECT_EQ(t.at("eelab").at("max_cot").get<double>(), cmax) << t.dump();
    EXPECT_EQ(t.at("eelab").at("min_cot").get<double>(), cmin) << t.dump();
  }
  EXPECT_EQ(doc.at("tables")[0].at("paper").at("max_es_j").get<double>(),
            1.1967);  // the data file's Table 2, n = 5, (a)
  ASSERT_EQ(doc.at("claims").size(), 8u);
  for (const auto& c : doc.at("claims")) {
    std::string line = "| " + c.at("claim").get<std::string>();
    if (!c.at("against").is_null()) line += " — " + c.at("against").get<std::string>() + " ROV values";
    line += std::string(" | ") + (c.at("pass").get<bool>() ? "**PASS**" : "**FAIL**") + " |";
    EXPECT_NE(report_.find(line), std::string::npos) << line;
  }
  // Claims (3) and (5) recomputed here from the CSV rows and the data file's printed values
  // (an independent path to the verdict): the highest snake COT / energy against the ROV's
  // lowest, printed (Sect. 5.3: 1.8068, 2.2574e5 J) and physical (every ROV run of both grids).
  double snake_cot = -1, snake_e = -1, rov_cot = 1e300, rov_e = 1e300;
  for (const char* f : {"snake_lateral.csv", "snake_eel.csv"})
    for (const auto& r : rows(f))
      if (r.at("status") == "completed") {
        snake_cot = std::max(snake_cot, std::stod(r.at("cot")));
        snake_e = std::max(snake_e, std::stod(r.at("energy_j")));
      }
  for (const char* f : {"rov_paper_grid.csv", "rov_fine_grid.csv"})
    for (const auto& r : rows(f))
      if (r.at("status") == "completed") {
        rov_cot = std::min(rov_cot, std::stod(r.at("cot")));
        rov_e = std::min(rov_e, std::stod(r.at("energy_j")));
      }
  const auto verdict = [&](const std::string& claim, const char* against) {
    for (const auto& c : doc.at("claims"))
      if (c.at("claim").get<std::string>().find(claim) != std::string::npos && !c.at("against").is_null() &&
          c.at("against").get<std::string>() == against)
        return c.at("pass").get<bool>();
    ADD_FAILURE() << "no claim " << claim << " against " << against;
    return false;
  };
  EXPECT_EQ(verdict("(3)", "printed"), snake_cot < 1.8068);
  EXPECT_EQ(verdict("(3)", "physical"), snake_cot < rov_cot);
  EXPECT_EQ(verdict("(5)", "printed"), snake_e < 2.2574e5);
  EXPECT_EQ(verdict("(5)", "physical"), snake_e < rov_e);
  EXPECT_EQ(doc.at("rov").at("min_cot_physical").get<double>(), rov_cot);

  // The markdown is report.md's text, but for the clock time of the "generated" line.
  const auto without_clock = [](std::string text) {
    return std::regex_replace(text, std::regex("\\| generated \\| [^\\n]*"), "| generated |");
  };
  EXPECT_EQ(without_clock(doc.at("markdown").get<std::string>()), without_clock(report_));
}
