// eelab_db_seed: fills a run store with generated runs and times typical list queries; also
// measures the two candidate layouts of the samples table and the commit latency.
//
//   eelab_db_seed [--runs N] [--db PATH] [--repeat R] [--durability full|normal] [--keep]
//                 [--skip-layout] [--skip-seed] [--reuse]
//
// --reuse times the queries on an existing database at --db instead of seeding a new one.
//
// Prints Markdown tables (medians over R repetitions). Timings are measurements on the machine
// at hand, never expectations: nothing here passes or fails on a number.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "db/internal/codec.hpp"
#include "db/internal/sqlite.hpp"
#include "db/sqlite_store.hpp"

namespace {

using namespace eelab::db;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Stats {
  double median = 0, p90 = 0, min = 0;
};
Stats summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s;
  if (v.empty()) return s;
  s.min = v.front();
  s.median = v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
  s.p90 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(v.size())))];
  return s;
}
Stats time_it(int repeat, const std::function<void()>& f) {
  f();  // warm the caches once
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0));
  }
  return summarize(t);
}

void remove_db(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

// A request/result pair shaped like the real documents (api/), with random parameters.
struct Generator {
  std::mt19937_64 rng{20240501};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int pick(int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); }

  json request() {
    const char* methods[] = {"bdf", "adams", "rk45"};
    json solver = {{"method", methods[pick(3)]},
                   {"rtol", pick(2) ? 1e-6 : 1e-8},
                   {"atol", 1e-8},
                   {"max_step_s", 0.0},
                   {"max_steps", 20000000}};
    if (pick(10) < 7) {
      return {{"robot", "snake"},
              {"snake",
               {{"links", 3 + pick(15)},
                {"link_length_m", 0.28},
                {"link_mass_kg", 0.6597},
                {"ct", 0.2639},
                {"cn", 8.4},
                {"mu_n", 0.3958},
                {"lambda1", 2.2988e-07},
                {"lambda2", 0.00043103},
                {"lambda3", 2.2629e-05},
                {"kp", 200.0},
                {"kd", 5.0},
                {"current_m_s", {0.0, 0.0}}}},
              {"gait",
               {{"pattern", pick(2) ? "lateral" : "eel"},
                {"alpha_deg", 10 + pick(50)},
                {"omega_deg_s", std::round(uni(30, 240))},
                {"delta_deg", 10 + 5 * pick(10)},
                {"gamma_deg", 0.0}}},
              {"solver", solver},
              {"stop", {{"distance_m", 4.0}, {"metric", "euclidean"}, {"max_time_s", 1000.0}}},
              {"output", {{"rate_hz", 50.0}}}};
    }
    return {{"robot", "rov"},
            {"thrust", {{"tau", {500.0 * (1 + pick(8)), 0.0, 0.0, 0.0, 0.0, 0.0}}}},
            {"initial", {{"pose", {0, 0, 0, 0, 0, 0}}, {"velocity", {0, 0, -2, 0, 0, 0}}}},
            {"solver", solver},
            {"stop", {{"distance_m", 4.0}, {"metric", "rise"}, {"max_time_s", 600.0}}},
            {"output", {{"rate_hz", 50.0}}}};
  }

  json result() {
    const double t = uni(2, 200), e = uni(1, 10000);
    json j = {{"status", "completed"},
              {"distance_m", 4.0},
              {"time_s", t},
              {"energy_j", e},
              {"energy_abs_j", e * 1.1},
              {"energy_positive_j", e * 1.05},
              {"mean_power_w", e / t},
              {"mean_speed_m_s", 4.0 / t},
              {"max_speed_m_s", 8.0 / t},
              {"energy_balance_residual", uni(0, 1e-6)},
              {"energy_balance", {{"actuator_work_j", e}, {"dissipated_j", e * 0.9}}},
              {"solver", {{"method", "bdf"}, {"steps", 1289}, {"rhs_evals", 2079}}},
              {"final", {{"x_m", uni(-4, 4)}, {"y_m", uni(-4, 4)}}},
              {"message", "distance reached"},
              {"version", {{"release", "0.1.0"}, {"commit", "seed"}}}};
    if (pick(50) != 0) j["cot"] = uni(0.01, 2.0);
    return j;
  }
};

SampleTable samples_2000() {
  SampleTable t;
  t.columns = {"t_s",     "x_m",       "y_m",     "z_m",      "roll_rad",  "pitch_rad",
               "yaw_rad", "speed_m_s", "power_w", "energy_j", "distance_m"};
  for (int i = 0; i < 2000; ++i) {
    const double ts = i * 0.02;
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      t.values.push_back(std::sin(ts * static_cast<double>(c + 1)) * 3.7 + ts);
  }
  return t;
}

// --- samples layout: one BLOB per run vs one row per sample -------------------------------------
void samples_layout(const std::string& dir, int runs, int repeat) {
  namespace sql = eelab::db::sql;
  const SampleTable t = samples_2000();
  const std::size_t cols = t.columns.size(), rows = t.rows();
  std::printf("\n## Samples layout (%d runs x %zu samples x %zu columns, synchronous=FULL, WAL)\n\n", runs, rows, cols);
  std::printf("| layout | write one run (ms, median) | read one run (ms, median) | bytes on disk per run |\n");
  std::printf("|---|---|---|---|\n");
  for (int layout = 0; layout < 2; ++layout) {
    const std::string path = dir + (layout == 0 ? "/layout_blob.db" : "/layout_rows.db");
    remove_db(path);
    sql::Connection c(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    c.exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL;");
    if (layout == 0)
      c.exec(
          "CREATE TABLE samples (run_id TEXT PRIMARY KEY, columns TEXT NOT NULL, row_count INTEGER NOT NULL, data BLOB "
          "NOT NULL)");
    else
      c.exec(
          "CREATE TABLE samples (run_id TEXT NOT NULL, i INTEGER NOT NULL, t_s REAL, x_m REAL, y_m REAL, z_m REAL, "
          "roll_rad REAL, pitch_rad REAL, yaw_rad REAL, speed_m_s REAL, power_w REAL, energy_j REAL, distance_m REAL, "
          "PRIMARY KEY (run_id, i)) WITHOUT ROWID");
    sql::Statement ins(c, layout == 0 ? "INSERT INTO samples VALUES (?, ?, ?, ?)"
                                      : "INSERT INTO samples VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    const std::string columns_json = json(t.columns).dump();
    std::vector<double> write_ms;
    for (int r = 0; r < runs; ++r) {
      const std::string id = "run" + std::to_string(r);
      const auto t0 = Clock::now();
      sql::Transaction tx(c);
      if (layout == 0) {
        const auto blob = eelab::db::detail::pack_doubles(t.values);
        ins.bind(1, id).bind(2, columns_json).bind(3, static_cast<std::int64_t>(rows));
        ins.bind_blob(4, blob.data(), blob.size());
        ins.run();
      } else {
        for (std::size_t i = 0; i < rows; ++i) {
          ins.bind(1, id).bind(2, static_cast<std::int64_t>(i));
          for (std::size_t k = 0; k < cols; ++k) ins.bind(static_cast<int>(3 + k), t.values[i * cols + k]);
          ins.run();
        }
      }
      tx.commit();
      write_ms.push_back(ms_since(t0));
    }
    sql::Statement sel(c, layout == 0 ? "SELECT columns, row_count, data FROM samples WHERE run_id = ?"
                                      : "SELECT * FROM samples WHERE run_id = ? ORDER BY i");
    std::size_t check = 0;
    const Stats read = time_it(repeat, [&] {
      sql::Reset reset(sel);
      sel.bind(1, "run" + std::to_string(runs / 2));
      std::vector<double> values;
      if (layout == 0) {
        if (sel.step()) {
          const auto b = sel.blob(2);
          values = eelab::db::detail::unpack_doubles(b.data(), b.size());
        }
      } else {
        values.reserve(rows * cols);
        while (sel.step())
          for (std::size_t k = 0; k < cols; ++k) values.push_back(sel.real(static_cast<int>(2 + k)));
      }
      check = values.size();
    });
    if (check != rows * cols) std::fprintf(stderr, "layout %d read back %zu values\n", layout, check);
    c.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    const auto pages = std::get<std::int64_t>(sql::query_value(c, "PRAGMA page_count"));
    const auto page_size = std::get<std::int64_t>(sql::query_value(c, "PRAGMA page_size"));
    std::printf("| %s | %.2f | %.3f | %.0f |\n",
                layout == 0 ? "one row per run, BLOB of packed doubles" : "one row per sample (11 REAL columns)",
                summarize(write_ms).median, read.median, static_cast<double>(pages * page_size) / runs);
    c.close();
    remove_db(path);
  }
  std::printf("\n(raw doubles: %zu bytes per run)\n", rows * cols * 8);
}

// --- commit latency ----------------------------------------------------------------------------
void commit_latency(const std::string& dir, int repeat) {
  std::printf("\n## Commit latency of one write (create_run, waited for; median of %d)\n\n", repeat);
  std::printf("| synchronous | ms (median) | ms (p90) |\n|---|---|---|\n");
  Generator g;
  for (Durability d : {Durability::full, Durability::normal}) {
    const std::string path = dir + "/latency.db";
    remove_db(path);
    StoreOptions o;
    o.durability = d;
    auto store = SqliteStore::open(path, o);
    const std::string req = g.request().dump();
    const Stats s = time_it(repeat, [&] {
      NewRun in;
      in.request_json = in.normalized_request_json = req;
      in.request_hash = "h";
      in.version = "seed";
      store.create_run(std::move(in));
    });
    std::printf("| %s | %.2f | %.2f |\n", d == Durability::full ? "FULL" : "NORMAL", s.median, s.p90);
  }
  remove_db(dir + "/latency.db");
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100'000, repeat = 21;
  std::string db = "/tmp/eelab_seed.db";
  Durability durability = Durability::full;
  bool keep = false, layout = true, seed = true, reuse = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") runs = std::stoi(next());
    else if (a == "--db") db = next();
    else if (a == "--repeat") repeat = std::stoi(next());
    else if (a == "--durability") durability = next() == "normal" ? Durability::normal : Durability::full;
    else if (a == "--keep") keep = true;
    else if (a == "--skip-layout") layout = false;
    else if (a == "--skip-seed") seed = false;
    else if (a == "--reuse") reuse = true;
    else {
      std::cerr << "usage: eelab_db_seed [--runs N] [--db PATH] [--repeat R] [--durability full|normal] [--keep] "
                   "[--skip-layout] [--skip-seed] [--reuse]\n";
      return 2;
    }
  }
  const std::string dir = std::filesystem::path(db).parent_path().string();
  if (layout) {
    samples_layout(dir.empty() ? "." : dir, 200, repeat);
    commit_latency(dir.empty() ? "." : dir, repeat);
  }
  if (!seed) return 0;

  StoreOptions options;
  options.durability = durability;
  std::string sweep_id, sample_run, some_run;
  if (reuse && std::filesystem::exists(db)) {
    {
      namespace sql = eelab::db::sql;
      sql::Connection c(db, SQLITE_OPEN_READWRITE);
      sweep_id = std::get<std::string>(sql::query_value(c, "SELECT id FROM sweeps LIMIT 1"));
      sample_run = std::get<std::string>(sql::query_value(c, "SELECT run_id FROM samples LIMIT 1"));
      some_run = std::get<std::string>(sql::query_value(c, "SELECT id FROM runs ORDER BY seq DESC LIMIT 1"));
      runs = static_cast<int>(std::get<std::int64_t>(sql::query_value(c, "SELECT count(*) FROM runs")));
    }
    auto store = SqliteStore::open(db, options);
    const auto t1 = Clock::now();
    store.optimize();
    std::printf("\nreusing %s (%d runs); ANALYZE: %.0f ms\n", db.c_str(), runs, ms_since(t1));
  } else {
    remove_db(db);
    auto store = SqliteStore::open(db, options);
    Generator g;
    NewSweep sw;
    sw.spec_json = R"({"vary":{"gait.alpha_deg":[10,20,30]}})";
    sweep_id = store.create_sweep(sw).id;
    const char* tags[] = {"paper", "fig3", "fig4", "baseline", "eel-study", "rov-trials", "draft", "final"};
    const auto base = std::chrono::system_clock::now() - std::chrono::hours(24 * 365);
    const auto t0 = Clock::now();
    std::vector<std::future<RunRecord>> created;
    std::vector<std::future<void>> writes;
    created.reserve(static_cast<std::size_t>(runs));
    const SampleTable samples = samples_2000();
    auto drain = [&] {
      for (auto& f : created) {
        const RunRecord r = f.get();
        some_run = r.id;
        if (g.pick(20) == 0) continue;  // 5 % stay queued
        writes.push_back(store.mark_running(r.id));
        if (g.pick(19) == 0) continue;  // ~5 % stay running
        FinishRun fin;
        fin.result_json = g.result().dump();
        if (sample_run.empty() || g.pick(500) == 0) {  // ~200 runs carry a 2000-sample series
          fin.samples = samples;
          sample_run = r.id;
        }
        writes.push_back(store.finish_run(r.id, fin));
      }
      created.clear();
      for (auto& w : writes) w.get();
      writes.clear();
    };
    for (int i = 0; i < runs; ++i) {
      const json req = g.request();
      NewRun in;
      in.request_json = in.normalized_request_json = req.dump();
      in.request_hash = "0123456789abcdef";
      in.version = "0.1.0+seed";
      for (const char* t : tags)
        if (g.pick(6) == 0) in.tags.push_back(t);
      if (g.pick(4) == 0) in.note = "batch " + std::to_string(i / 1000) + " keyword" + std::to_string(i % 97);
      if (g.pick(10) == 0) in.sweep_id = sweep_id;
      in.created_at = base + std::chrono::seconds(300 * i);
      created.push_back(store.submit_run(std::move(in)));
      if (created.size() == 5000) drain();
    }
    drain();
    store.flush();
    const double seed_ms = ms_since(t0);
    const auto st = store.writer_stats();
    std::printf("\n## Seeding %d runs (%s)\n\n", runs,
                durability == Durability::full ? "synchronous=FULL" : "synchronous=NORMAL");
    std::printf("%.1f s, %.0f runs/s (create + mark_running + finish_run each); %llu writes in %llu transactions\n",
                seed_ms / 1000, runs / (seed_ms / 1000), static_cast<unsigned long long>(st.writes),
                static_cast<unsigned long long>(st.batches));
    const auto t1 = Clock::now();
    store.optimize();
    std::printf("ANALYZE: %.0f ms\n", ms_since(t1));
  }
  std::printf("file size: %.1f MB\n", static_cast<double>(std::filesystem::file_size(db)) / 1e6);

  const auto t2 = Clock::now();
  std::optional<SqliteStore> opened;
  opened.emplace(SqliteStore::open(db, options));  // includes quick_check
  SqliteStore& store = *opened;
  std::printf("open (quick_check + migrations check): %.0f ms\n", ms_since(t2));

  struct Case {
    std::string name;
    RunQuery q;
  };
  auto q = [](std::vector<std::pair<std::string, std::string>> p) { return parse_run_query(p); };
  const std::string day = format_utc(std::chrono::system_clock::now() - std::chrono::hours(24 * 200)).substr(0, 10);
  std::vector<Case> cases = {
      {"newest 50 (default sort)", q({})},
      {"newest 500", q({{"limit", "500"}})},
      {"robot=snake, sort=cot", q({{"robot", "snake"}, {"sort", "cot"}})},
      {"status=completed, sort=-mean_speed_m_s", q({{"status", "completed"}, {"sort", "-mean_speed_m_s"}})},
      {"cot_max=0.2, sort=cot", q({{"cot_max", "0.2"}, {"sort", "cot"}})},
      {"energy_j 100..500, sort=-energy_j",
       q({{"energy_j_min", "100"}, {"energy_j_max", "500"}, {"sort", "-energy_j"}})},
      {"mean_speed_m_s 0.04..0.05 (default sort)", q({{"mean_speed_m_s_min", "0.04"}, {"mean_speed_m_s_max", "0.05"}})},
      {"time_s 10..20, sort=time_s", q({{"time_s_min", "10"}, {"time_s_max", "20"}, {"sort", "time_s"}})},
      {"links=10, pattern=eel, sort=cot", q({{"links", "10"}, {"pattern", "eel"}, {"sort", "cot"}})},
      {"robot=rov, cot_max=0.5, sort=-tau_x_n", q({{"robot", "rov"}, {"cot_max", "0.5"}, {"sort", "-tau_x_n"}})},
      {"tag=paper (default sort)", q({{"tag", "paper"}})},
      {"tag=paper, sort=cot", q({{"tag", "paper"}, {"sort", "cot"}})},
      {"q=keyword42 (free text)", q({{"q", "keyword42"}})},
      {"sweep_id=..., sort=-cot", q({{"sweep_id", sweep_id}, {"sort", "-cot"}})},
      {"created_after/before (one day)",
       q({{"created_after", day + "T00:00:00Z"}, {"created_before", day + "T23:59:59Z"}})},
      {"status=queued", q({{"status", "queued"}})},
      {"status=completed, robot=snake, links=10, sort=-cot",
       q({{"status", "completed"}, {"robot", "snake"}, {"links", "10"}, {"sort", "-cot"}})},
      {"tag=paper, status=completed, sort=-mean_speed_m_s",
       q({{"tag", "paper"}, {"status", "completed"}, {"sort", "-mean_speed_m_s"}})},
      {"q=paper (free text, frequent)", q({{"q", "paper"}})},
      {"q=ke (free text, 2 characters: scan)", q({{"q", "ke"}})},
      {"sort=-id, limit 500", q({{"sort", "-id"}, {"limit", "500"}})},
  };
  std::printf("\n## list_runs over %d runs (limit 50 unless said; total count included; median of %d)\n\n", runs,
              repeat);
  std::printf("| query | total | ms (median) | ms (p90) |\n|---|---|---|---|\n");
  for (const auto& c : cases) {
    std::int64_t total = 0;
    const Stats s = time_it(repeat, [&] { total = store.list_runs(c.q).total; });
    std::printf("| %s | %lld | %.2f | %.2f |\n", c.name.c_str(), static_cast<long long>(total), s.median, s.p90);
  }
  // Deep pages: the page after 100 pages of sort=cot, fetched from its cursor.
  {
    RunQuery deep = q({{"sort", "cot"}});
    for (int i = 0; i < 100; ++i) deep.cursor = store.list_runs(deep).next_cursor;
    const Stats s = time_it(repeat, [&] { store.list_runs(deep); });
    std::printf("| sort=cot, page 101 (cursor) | | %.2f | %.2f |\n", s.median, s.p90);
    RunQuery deep_tail = q({{"sort", "-cot"}, {"limit", "500"}});
    int pages = 0;
    const auto t0 = Clock::now();
    for (;;) {
      const auto p = store.list_runs(deep_tail);
      ++pages;
      if (!p.next_cursor) break;
      deep_tail.cursor = p.next_cursor;
    }
    std::printf("| sort=-cot, all %d pages of 500 (walk) | | %.0f total | |\n", pages, ms_since(t0));
  }
  {
    const Stats g1 = time_it(repeat, [&] { store.get_run(some_run); });
    const Stats g2 = time_it(repeat, [&] { store.get_samples(sample_run); });
    std::printf("| get_run (with documents) | | %.3f | %.3f |\n", g1.median, g1.p90);
    std::printf("| get_samples (2000 x 11) | | %.3f | %.3f |\n", g2.median, g2.p90);
  }
  const auto t3 = Clock::now();
  const bool ok = store.integrity_check();
  std::printf("\nintegrity_check: %s in %.0f ms\n", ok ? "ok" : "FAILED", ms_since(t3));
  opened.reset();
  if (!keep) remove_db(db);
  return ok ? 0 : 1;
}
