// data/paper_grids.json (as built in): its published values are self-consistent, and the plan
// built from it has the grids the issue asks for.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sweep/paper.hpp"

using namespace eelab::sweep::paper;
using nlohmann::json;

TEST(PaperGrids, PublishedTablesSatisfyCotDefinition) {
  // COT = Es / (n m g d) with m = 0.6597 kg, g = 9.81, d = 4 m (model-notes §1), so every
  // table row's Es / COT is n m g d. The COT is printed to 4 decimals: allow its rounding
  // (0.5e-4 / COT) plus 0.1 %. This catches a mistyped value in the data file.
  const Grids g = builtin_grids();
  int checked = 0;
  for (const auto& [pattern, by_n] : g.tables)
    for (const auto& [n, by_sub] : by_n)
      for (const auto& [sub, e] : by_sub) {
        const double mgd = n * 0.6597 * 9.81 * 4.0;
        for (const auto& [es, cot] : {std::pair{e.max_es_j, e.max_cot}, std::pair{e.min_es_j, e.min_cot}}) {
          EXPECT_NEAR(es / cot / mgd, 1.0, 0.5e-4 / cot + 1e-3) << pattern << " n=" << n << " (" << sub << ")";
          ++checked;
        }
      }
  EXPECT_EQ(checked, 2 * 3 * 3 * 2);
  // The ROV's printed energy and COT: E / COT = m g d with m = 3184 kg (5 significant digits).
  const double mgd = 3184 * 9.81 * 4.0;
  EXPECT_NEAR(g.rov_energy_min_j / g.rov_cot_min / mgd, 1.0, 1e-4);
  EXPECT_NEAR(g.rov_energy_max_j / g.rov_cot_max / mgd, 1.0, 1e-4);
}

TEST(PaperGrids, FullPlanHasTheIssuesGrids) {
  const Plan plan = build_plan(builtin_grids(), false);
  std::size_t snake = 0, rov_paper = 0, rov_fine = 0;
  std::map<std::string, std::set<double>> alpha, omega, delta;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    const auto& p = plan.points[i];
    const auto& info = plan.info[i];
    ASSERT_TRUE(p.spec) << i;
    EXPECT_EQ(p.index, i);
    EXPECT_EQ(p.spec->output.rate_hz, 0.0);
    if (info.study == Study::rov_paper_grid) ++rov_paper;
    if (info.study == Study::rov_fine_grid) ++rov_fine;
    if (info.study != Study::snake) {
      EXPECT_EQ(p.spec->rov.tau[0], info.tau_x_n);
      continue;
    }
    ++snake;
    EXPECT_EQ(p.spec->snake.params.links, info.links);
    const std::string key = info.subfigure + std::to_string(info.links);
    alpha[key].insert(p.spec->snake.gait.alpha_deg);
    omega[key].insert(p.spec->snake.gait.omega_deg_s);
    delta[key].insert(p.spec->snake.gait.delta_deg);
  }
  EXPECT_EQ(snake, 450u);
  EXPECT_EQ(rov_paper, 4u);  // 2000:8000:2000
  EXPECT_EQ(rov_fine, 25u);  // 2000:8000:250
  // (a): δ = 360°/(n−1), α 20..30, ω 20..90, 5 values each.
  EXPECT_EQ(delta["a5"], (std::set<double>{90}));
  EXPECT_EQ(delta["a10"], (std::set<double>{40}));
  ASSERT_EQ(delta["a20"].size(), 1u);
  EXPECT_NEAR(*delta["a20"].begin(), 360.0 / 19.0, 1e-9);
  EXPECT_EQ(alpha["a5"], (std::set<double>{20, 22.5, 25, 27.5, 30}));
  EXPECT_EQ(omega["a5"], (std::set<double>{20, 37.5, 55, 72.5, 90}));
  // (b): α = 30, ω 90..210, δ 30..90.
  EXPECT_EQ(alpha["b10"], (std::set<double>{30}));
  EXPECT_EQ(omega["b10"], (std::set<double>{90, 120, 150, 180, 210}));
  EXPECT_EQ(delta["b10"], (std::set<double>{30, 45, 60, 75, 90}));
  // (c): ω = 30, α 30..50, δ 10..70.
  EXPECT_EQ(omega["c20"], (std::set<double>{30}));
  EXPECT_EQ(alpha["c20"], (std::set<double>{30, 35, 40, 45, 50}));
  EXPECT_EQ(delta["c20"], (std::set<double>{10, 25, 40, 55, 70}));
}

TEST(PaperGrids, QuickPlanIsCoarse) {
  const Plan plan = build_plan(builtin_grids(), true);
  std::size_t snake = 0, rov = 0;
  for (std::size_t i = 0; i < plan.points.size(); ++i) (plan.info[i].study == Study::snake ? snake : rov)++;
  EXPECT_EQ(snake, 2u * 3u * 3u * 4u);  // two values per free axis
  EXPECT_EQ(rov, 4u + 7u);
}

TEST(PaperGrids, BadDocumentNamesTheEntry) {
  const json good = json::parse(builtin_grids_text());
  auto field_of = [](const json& doc) -> std::string {
    try {
      parse_grids(doc, "test");
    } catch (const eelab::api::ProblemError& e) {
      EXPECT_EQ(e.problem().type, "/problems/invalid-paper-grids");
      return e.problem().errors.at(0).field;
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of(good), "(accepted)");
  json d = good;
  d.erase("solver");
  EXPECT_EQ(field_of(d), "solver");
  d = good;
  d["snake"]["published"]["eel"]["5"]["a"].erase("min_cot");
  EXPECT_EQ(field_of(d), "snake.published.eel.5.a.min_cot");
  d = good;
  d["rov"]["fine_grid"]["range"]["step"] = 0;
  EXPECT_EQ(field_of(d), "rov.fine_grid.range");
  d = good;
  d["snake"]["subfigures"][1]["axes"][0]["range"]["count"] = 0;
  EXPECT_EQ(field_of(d), "snake.subfigures[1].axes[0]");
}
