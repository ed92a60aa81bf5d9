// list_runs over 10 000 generated runs, checked against an independent in-memory filter and
// sort: every page concatenated equals the reference order, the total is right on every page,
// no duplicates, no gaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <variant>

#include "db_test_util.hpp"

namespace eelab::db::test {
namespace {

using nlohmann::json;
using Key = std::variant<std::int64_t, double, std::string>;

struct Ref {
  std::string id, robot, status, created_at;
  std::optional<std::string> started_at, finished_at, sweep_id, pattern, solver_method;
  std::map<std::string, std::optional<double>> num;  // every numeric summary field but links
  std::optional<std::int64_t> links;
  std::vector<std::string> tags;
  std::string note;

  std::optional<Key> key(const std::string& f) const {
    if (f == "id") return id;
    if (f == "created_at") return created_at;
    if (f == "started_at") return started_at ? std::optional<Key>(*started_at) : std::nullopt;
    if (f == "finished_at") return finished_at ? std::optional<Key>(*finished_at) : std::nullopt;
    if (f == "links") return links ? std::optional<Key>(*links) : std::nullopt;
    const auto& v = num.at(f);
    return v ? std::optional<Key>(*v) : std::nullopt;
  }
};

std::string lower(std::string s) {
  for (auto& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

class ListRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    store_ = new SqliteStore(SqliteStore::open(dir_->file("list.db"), fast_options()));
    std::mt19937_64 rng(20240501);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };

    NewSweep sw;
    sw.spec_json = "{}";
    sweep_a_ = store_->create_sweep(sw).id;
    sweep_b_ = store_->create_sweep(sw).id;

    const auto base = parse_utc("2024-01-01T00:00:00Z").value();
    const char* kTags[] = {"paper", "fig3", "fig4", "eel-study", "Baseline"};
    const char* kMethods[] = {"bdf", "adams", "rk45"};
    std::vector<std::future<RunRecord>> created;
    std::vector<Ref> refs(kRuns);
    std::vector<Timestamp> times(kRuns);
    for (int i = 0; i < kRuns; ++i) {
      Ref& r = refs[static_cast<std::size_t>(i)];
      const bool snake = pick(10) < 7;
      const std::string method = kMethods[pick(3)];
      const double rtol = pick(2) ? 1e-6 : 1e-8;
      json req;
      if (snake) {
        r.links = 3 + pick(10);
        r.pattern = pick(2) ? "lateral" : "eel";
        const double alpha = 20 + 5 * pick(5), omega = std::round(uni(60, 180) * 10) / 10, delta = 40 + pick(3) * 10,
                     gamma = pick(4) == 0 ? 5.0 : 0.0;
        req = snake_request(*r.links, *r.pattern, alpha, omega, delta, gamma, method, rtol);
        r.num["alpha_deg"] = alpha, r.num["omega_deg_s"] = omega, r.num["delta_deg"] = delta,
        r.num["gamma_deg"] = gamma;
        r.num["tau_x_n"] = std::nullopt;
      } else {
        const double tau = 1000.0 * (1 + pick(3));
        req = rov_request(tau, method, rtol);
        for (const char* f : {"alpha_deg", "omega_deg_s", "delta_deg", "gamma_deg"}) r.num[f] = std::nullopt;
        r.num["tau_x_n"] = tau;
      }
      r.robot = snake ? "snake" : "rov";
      r.solver_method = method;
      r.num["rtol"] = rtol;
      for (const auto& t : kTags)
        if (pick(4) == 0) r.tags.push_back(t);
      if (pick(3) == 0) r.note = "Run " + std::to_string(i) + " about Keyword" + std::to_string(i % 13);
      if (i % 50 == 0) r.note += " progress 50%_x";
      if (i % 53 == 0) r.note += " 50 percent";
      const int s = pick(10);
      if (s < 2) r.sweep_id = sweep_a_;
      else if (s < 3) r.sweep_id = sweep_b_;
      // Every tenth run shares the previous run's millisecond: ties in created_at.
      times[static_cast<std::size_t>(i)] =
          (i % 10 == 5) ? times[static_cast<std::size_t>(i - 1)]
                        : base + std::chrono::seconds(60 * i) + std::chrono::milliseconds(pick(1000));
      NewRun in = new_run(req, r.tags, r.note);
      in.sweep_id = r.sweep_id;
      in.created_at = times[static_cast<std::size_t>(i)];
      r.created_at = format_utc(*in.created_at);
      created.push_back(store_->submit_run(std::move(in)));
    }
    for (int i = 0; i < kRuns; ++i)
      refs[static_cast<std::size_t>(i)].id = created[static_cast<std::size_t>(i)].get().id;

    std::vector<std::future<void>> writes;
    for (int i = 0; i < kRuns; ++i) {
      Ref& r = refs[static_cast<std::size_t>(i)];
      for (const char* f :
           {"distance_m", "time_s", "energy_j", "cot", "mean_power_w", "mean_speed_m_s", "energy_balance_residual"})
        r.num[f] = std::nullopt;
      const int s = pick(20);
      if (s < 2) {
        r.status = "queued";
        continue;
      }
      const auto started = times[static_cast<std::size_t>(i)] + std::chrono::seconds(5);
      r.started_at = format_utc(started);
      writes.push_back(store_->mark_running(r.id, started));
      if (s < 4) {
        r.status = "running";
        continue;
      }
      FinishRun fin;
      fin.status = s < 15   ? RunState::completed
                   : s < 17 ? RunState::time_limit
                   : s < 19 ? RunState::diverged
                            : RunState::failed;
      r.status = to_string(fin.status);
      const double t = std::round(uni(2, 60) * 1000) / 1000;
      fin.finished_at = started + std::chrono::milliseconds(static_cast<long>(t * 1000));
      r.finished_at = format_utc(*fin.finished_at);
      if (fin.status != RunState::failed) {
        const double distance = fin.status == RunState::completed ? 4.0 : uni(0, 4);
        const std::optional<double> cot =
            pick(20) == 0 ? std::nullopt : std::optional<double>(std::round(uni(0, 1) * 200) / 200);
        const double energy = uni(1, 10000), power = energy / t, speed = std::round(uni(0.05, 1.5) * 100) / 100,
                     residual = uni(0, 1e-6);
        fin.result_json = result_doc(distance, t, energy, cot, power, speed, residual, r.status).dump();
        r.num["distance_m"] = distance, r.num["time_s"] = t, r.num["energy_j"] = energy, r.num["cot"] = cot;
        r.num["mean_power_w"] = power, r.num["mean_speed_m_s"] = speed, r.num["energy_balance_residual"] = residual;
      } else {
        fin.message = "exception in solver";
      }
      writes.push_back(store_->finish_run(r.id, fin));
    }
    for (auto& w : writes) w.get();
    refs_ = new std::vector<Ref>(std::move(refs));
  }

  static void TearDownTestSuite() {
    expect_integrity(*store_);
    delete store_;
    delete refs_;
    delete dir_;
  }

  using Pred = std::function<bool(const Ref&)>;

  // The reference answer: filter, then order by (non-null first) value, id; nulls by id.
  static std::vector<std::string> reference(const Pred& keep, const std::string& sort) {
    const bool desc = !sort.empty() && sort[0] == '-';
    const std::string field = desc ? sort.substr(1) : sort;
    std::vector<const Ref*> rows;
    for (const auto& r : *refs_)
      if (keep(r)) rows.push_back(&r);
    std::sort(rows.begin(), rows.end(), [&](const Ref* a, const Ref* b) {
      const auto ka = a->key(field), kb = b->key(field);
      if (ka.has_value() != kb.has_value()) return ka.has_value();  // nulls last, both directions
      if (ka && *ka != *kb) return desc ? *kb < *ka : *ka < *kb;
      return desc ? b->id < a->id : a->id < b->id;
    });
    std::vector<std::string> ids;
    for (const Ref* r : rows) ids.push_back(r->id);
    return ids;
  }

  static void check(RunQuery q, const Pred& keep) {
    SCOPED_TRACE("sort=" + q.sort + " limit=" + std::to_string(q.limit));
    const auto expected = reference(keep, q.sort);
    std::vector<std::string> got;
    std::set<std::string> seen;
    const bool desc = q.sort[0] == '-';
    const std::string field = desc ? q.sort.substr(1) : q.sort;
    std::size_t pages = 0;
    for (;;) {
      const RunPage page = store_->list_runs(q);
      ++pages;
      ASSERT_EQ(page.total, static_cast<std::int64_t>(expected.size()));
      ASSERT_LE(page.items.size(), q.limit);
      for (const auto& item : page.items) {
        EXPECT_TRUE(seen.insert(item.id).second) << "duplicate " << item.id;
        got.push_back(item.id);
        EXPECT_TRUE(item.request_json.empty());  // no documents unless asked
      }
      if (!page.next_cursor) break;
      ASSERT_EQ(page.items.size(), q.limit) << "a page before the last is short";
      ASSERT_LT(pages, expected.size() + 2) << "pagination does not end";
      q.cursor = page.next_cursor;
    }
    EXPECT_EQ(pages, std::max<std::size_t>(1, (expected.size() + q.limit - 1) / q.limit));
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "at position " << i;
  }

  static const Ref& ref(const std::string& id) {
    for (const auto& r : *refs_)
      if (r.id == id) return r;
    throw std::runtime_error("no ref " + id);
  }

  // The cases: one test process seeds the 10 000 runs once and runs them all.
  static void DefaultSortNewestFirst();
  static void ByCotBothDirectionsWithTiesAndNulls();
  static void ByLinksAmongSnakesAndWithNullLinks();
  static void RangeFilters();
  static void TagAndFreeText();
  static void CreatedWindowAndSweep();
  static void NullableTextSorts();
  static void CombinedEqualityFilters();
  static void ItemsCarryTheirSummaryAndDocumentsOnRequest();

  static constexpr int kRuns = 10'000;
  static TempDir* dir_;
  static SqliteStore* store_;
  static std::vector<Ref>* refs_;
  static std::string sweep_a_, sweep_b_;
};
TempDir* ListRuns::dir_ = nullptr;
SqliteStore* ListRuns::store_ = nullptr;
std::vector<Ref>* ListRuns::refs_ = nullptr;
std::string ListRuns::sweep_a_, ListRuns::sweep_b_;

bool in(const std::optional<double>& v, double lo, double hi) { return v && *v >= lo && *v <= hi; }

void ListRuns::DefaultSortNewestFirst() {
  RunQuery q;
  q.limit = 500;
  check(q, [](const Ref&) { return true; });
  q.sort = "-id";
  check(q, [](const Ref&) { return true; });
  q.sort = "id";  // a filter that matches most runs: the page walks the primary key's index
  q.limit = 450;
  q.robot = "snake";
  check(q, [](const Ref& r) { return r.robot == "snake"; });
}

void ListRuns::ByCotBothDirectionsWithTiesAndNulls() {
  RunQuery q;
  q.sort = "cot";
  q.limit = 137;
  check(q, [](const Ref&) { return true; });
  q.sort = "-cot";
  q.limit = 250;
  q.status = "completed";
  check(q, [](const Ref& r) { return r.status == "completed"; });
}

void ListRuns::ByLinksAmongSnakesAndWithNullLinks() {
  RunQuery q;
  q.sort = "links";
  q.limit = 333;
  q.robot = "snake";
  check(q, [](const Ref& r) { return r.robot == "snake"; });
  RunQuery all;
  all.sort = "-links";
  all.limit = 499;
  check(all, [](const Ref&) { return true; });
}

void ListRuns::RangeFilters() {
  RunQuery q;
  q.sort = "mean_speed_m_s";
  q.limit = 100;
  q.ranges = {{"cot", std::nullopt, 0.5}, {"energy_j", 2000.0, std::nullopt}};
  check(q, [](const Ref& r) { return in(r.num.at("cot"), -1e300, 0.5) && in(r.num.at("energy_j"), 2000, 1e300); });
  RunQuery speed;
  speed.sort = "-cot";
  speed.limit = 64;
  speed.ranges = {{"mean_speed_m_s", 0.3, 0.6}, {"time_s", 10.0, 30.0}, {"links", 5.0, 8.0}};
  check(speed, [](const Ref& r) {
    return in(r.num.at("mean_speed_m_s"), 0.3, 0.6) && in(r.num.at("time_s"), 10, 30) && r.links && *r.links >= 5 &&
           *r.links <= 8;
  });
}

void ListRuns::TagAndFreeText() {
  RunQuery q;
  q.tag = "paper";
  q.sort = "-time_s";
  q.limit = 77;
  check(q, [](const Ref& r) { return std::find(r.tags.begin(), r.tags.end(), "paper") != r.tags.end(); });
  RunQuery t;
  t.text = "keyword3";  // case-insensitive: the notes say "Keyword3"
  t.sort = "id";
  t.limit = 50;
  auto has = [](const Ref& r, const std::string& needle) {
    if (lower(r.note).find(lower(needle)) != std::string::npos) return true;
    for (const auto& tag : r.tags)
      if (lower(tag).find(lower(needle)) != std::string::npos) return true;
    return false;
  };
  check(t, [&](const Ref& r) { return has(r, "keyword3"); });
  t.text = "baseline";  // a tag spelled "Baseline"
  check(t, [&](const Ref& r) { return has(r, "baseline"); });
  t.text = "50";  // two characters: the scan of run_text, not the trigram index
  check(t, [&](const Ref& r) { return has(r, "50"); });
  t.text = "50%_";  // % and _ are literal, not wildcards
  check(t, [&](const Ref& r) { return has(r, "50%_"); });
  EXPECT_GT(store_->list_runs(t).total, 0);
  EXPECT_LT(store_->list_runs(t).total, store_
                                            ->list_runs([] {
                                              RunQuery x;
                                              x.text = "50";
                                              return x;
                                            }())
                                            .total);
}

void ListRuns::CreatedWindowAndSweep() {
  RunQuery q;
  q.created_after = "2024-01-02T00:00:00Z";
  q.created_before = "2024-01-04T12:00:00+00:00";
  q.ranges = {{"time_s", 5.0, 40.0}};
  q.sort = "created_at";
  q.limit = 60;
  const std::string lo = "2024-01-02T00:00:00.000Z", hi = "2024-01-04T12:00:00.000Z";
  check(q, [&](const Ref& r) { return r.created_at > lo && r.created_at < hi && in(r.num.at("time_s"), 5, 40); });
  RunQuery s;
  s.sweep_id = sweep_a_;
  s.sort = "-energy_balance_residual";
  s.limit = 41;
  check(s, [](const Ref& r) { return r.sweep_id == sweep_a_; });
}

void ListRuns::NullableTextSorts() {
  RunQuery q;
  q.sort = "started_at";
  q.limit = 500;
  check(q, [](const Ref&) { return true; });
  q.sort = "-finished_at";
  q.limit = 300;
  q.robot = "rov";
  check(q, [](const Ref& r) { return r.robot == "rov"; });
}

void ListRuns::CombinedEqualityFilters() {
  RunQuery q;
  q.pattern = "eel";
  q.solver_method = "rk45";
  q.sort = "-alpha_deg";
  q.limit = 10;
  check(q, [](const Ref& r) { return r.pattern == "eel" && r.solver_method == "rk45"; });
  RunQuery rov;
  rov.robot = "rov";
  rov.sort = "tau_x_n";
  rov.limit = 500;
  check(rov, [](const Ref& r) { return r.robot == "rov"; });
  RunQuery one;  // a chain of single-item pages
  one.tag = "fig4";
  one.status = "running";
  one.sort = "-omega_deg_s";
  one.limit = 1;
  check(one, [](const Ref& r) {
    return r.status == "running" && std::find(r.tags.begin(), r.tags.end(), "fig4") != r.tags.end();
  });
  RunQuery none;
  none.links = 999;
  check(none, [](const Ref&) { return false; });
  const auto empty = store_->list_runs(none);
  EXPECT_TRUE(empty.items.empty());
  EXPECT_FALSE(empty.next_cursor);
}

void ListRuns::ItemsCarryTheirSummaryAndDocumentsOnRequest() {
  RunQuery q;
  q.sort = "-energy_j";
  q.limit = 20;
  q.include_documents = true;
  const auto page = store_->list_runs(q);
  ASSERT_EQ(page.items.size(), 20u);
  for (const auto& item : page.items) {
    const Ref& r = ref(item.id);
    EXPECT_EQ(item.summary.energy_j, r.num.at("energy_j"));
    EXPECT_EQ(item.summary.cot, r.num.at("cot"));
    EXPECT_EQ(item.summary.links, r.links);
    EXPECT_EQ(item.tags, r.tags);
    EXPECT_EQ(to_string(item.status), r.status);
    EXPECT_FALSE(item.normalized_request_json.empty());
    EXPECT_TRUE(item.result_json);
  }
}

TEST_F(ListRuns, EveryPageMatchesAnIndependentReference) {
  {
    SCOPED_TRACE("DefaultSortNewestFirst");
    DefaultSortNewestFirst();
  }
  {
    SCOPED_TRACE("ByCotBothDirectionsWithTiesAndNulls");
    ByCotBothDirectionsWithTiesAndNulls();
  }
  {
    SCOPED_TRACE("ByLinksAmongSnakesAndWithNullLinks");
    ByLinksAmongSnakesAndWithNullLinks();
  }
  {
    SCOPED_TRACE("RangeFilters");
    RangeFilters();
  }
  {
    SCOPED_TRACE("TagAndFreeText");
    TagAndFreeText();
  }
  {
    SCOPED_TRACE("CreatedWindowAndSweep");
    CreatedWindowAndSweep();
  }
  {
    SCOPED_TRACE("NullableTextSorts");
    NullableTextSorts();
  }
  {
    SCOPED_TRACE("CombinedEqualityFilters");
    CombinedEqualityFilters();
  }
  {
    SCOPED_TRACE("ItemsCarryTheirSummaryAndDocumentsOnRequest");
    ItemsCarryTheirSummaryAndDocumentsOnRequest();
  }
}

}  // namespace
}  // namespace eelab::db::test
