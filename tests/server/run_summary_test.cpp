// server/run_summary.hpp: the summary written as text is byte for byte the dump of the summary
// as a JSON value (the reference), for random records with every optional present or absent.
#include "server/run_summary.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <random>

#include "api/json_text.hpp"

using namespace eelab;
using namespace eelab::server;

namespace {
template <class T, class Make>
std::optional<T> maybe(std::mt19937_64& rng, Make make) {
  if (rng() % 3 == 0) return std::nullopt;
  return make();
}
}  // namespace

TEST(RunSummary, TextEqualsTheDumpOfTheDocumentOnRandomRecords) {
  std::mt19937_64 rng(18122026);
  const std::vector<std::string> texts = {"", "lateral", "é \"q\" \\ \n", "bad \xfe byte", "01JABCDEF"};
  const std::vector<double> specials = {
      0.0, -0.0, 59.0, 1e-6, 1e17, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  auto text = [&] { return texts[rng() % texts.size()]; };
  auto number = [&] { return rng() % 2 ? specials[rng() % specials.size()] : std::bit_cast<double>(rng()); };
  for (int i = 0; i < 300; ++i) {
    db::RunRecord r;
    r.id = text();
    r.robot = rng() % 2 ? "snake" : "rov";
    r.status = static_cast<db::RunState>(rng() % 7);
    r.created_at = text();
    r.started_at = maybe<std::string>(rng, text);
    r.finished_at = maybe<std::string>(rng, text);
    r.sweep_id = maybe<std::string>(rng, text);
    for (std::uint64_t k = rng() % 4; k > 0; --k) r.tags.push_back(text());
    r.note = text();
    r.version = text();
    r.request_hash = text();
    auto& s = r.summary;
    s.links = maybe<std::int64_t>(rng, [&] { return static_cast<std::int64_t>(rng()); });
    s.pattern = maybe<std::string>(rng, text);
    s.solver_method = maybe<std::string>(rng, text);
    for (auto* d : {&s.alpha_deg, &s.omega_deg_s, &s.delta_deg, &s.gamma_deg, &s.tau_x_n, &s.rtol, &s.distance_m,
                    &s.time_s, &s.energy_j, &s.cot, &s.mean_power_w, &s.mean_speed_m_s, &s.energy_balance_residual})
      *d = maybe<double>(rng, number);
    std::string out;
    api::JsonWriter w(out);
    write_summary(w, r);
    ASSERT_EQ(out, api::dump_json_text(summary_document(r))) << "record " << i;
  }
}
