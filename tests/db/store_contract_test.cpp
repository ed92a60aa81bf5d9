// The store contract (db/store.hpp), backend-neutral: every case reaches the store through
// db::open_store(target) and the db::Store interface only, and runs once per backend:
//   Backends/StoreContract.*/sqlite      a SQLite file in a temporary directory (always);
//   Backends/StoreContract.*/postgresql  a fresh, empty database per test on the PostgreSQL
//       server of EELAB_TEST_PG_URL (e.g. postgresql://postgres@127.0.0.1:5433/postgres; the
//       test creates eelab_test_<pid>_<n> there with psql and drops it afterwards). Skipped,
//       saying so, when the variable is unset; failed when it is set and the server or the
//       backend cannot be used. scripts/test-postgres.sh starts a throwaway server and sets it.
// Every expected value is computed here (reference filters and sorts over the test's own record
// of what it wrote, counts of what it did), never read back from the store first.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <variant>

#include "db/open_store.hpp"
#include "db_test_util.hpp"  // TempDir and the request/result documents (not the SQLite class)

namespace eelab::db::test {
namespace {

using nlohmann::json;

enum class Backend { sqlite, postgresql };

const char* to_string(Backend b) { return b == Backend::sqlite ? "sqlite" : "postgresql"; }
std::string backend_name(const ::testing::TestParamInfo<Backend>& info) { return to_string(info.param); }
void PrintTo(Backend b, std::ostream* os) { *os << to_string(b); }  // "GetParam() = sqlite" in failures

// --- a fresh PostgreSQL database through psql (no libpq in the test) ---------------------------

std::string psql_binary() {
  if (const char* p = std::getenv("EELAB_PSQL"); p && *p) return p;
  const std::string debian = "/usr/lib/postgresql/15/bin/psql";
  return access(debian.c_str(), X_OK) == 0 ? debian : "psql";
}

// Runs `timeout 60 psql -X -q -v ON_ERROR_STOP=1 -d URL -c SQL`; returns its exit code and what
// it printed (stdout and stderr).
std::pair<int, std::string> run_psql(const std::string& url, const std::string& sql) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, "pipe failed"};
  const std::string psql = psql_binary();
  const pid_t pid = fork();
  if (pid < 0) return {-1, "fork failed"};
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    setenv("PGCONNECT_TIMEOUT", "5", 1);
    setenv("PGOPTIONS", "-c client_min_messages=warning", 1);
    execlp("timeout", "timeout", "60", psql.c_str(), "-X", "-q", "-v", "ON_ERROR_STOP=1", "-d", url.c_str(), "-c",
           sql.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

// postgresql://user@host:port/db?x=y -> the same URL naming database `name`.
std::string with_database(const std::string& url, const std::string& name) {
  const auto scheme = url.find("://");
  const auto slash = url.find('/', scheme == std::string::npos ? 0 : scheme + 3);
  const auto query = url.find('?', scheme == std::string::npos ? 0 : scheme + 3);
  if (slash == std::string::npos || (query != std::string::npos && query < slash))
    return url.substr(0, query) + "/" + name + (query == std::string::npos ? "" : url.substr(query));
  return url.substr(0, slash + 1) + name + (query == std::string::npos ? "" : url.substr(query));
}

// --- the fixture -------------------------------------------------------------------------------

#ifdef EELAB_POSTGRES_MODULE_FILE
// open_store loads the PostgreSQL module from beside the executable; this program is not eelab,
// so it names the module of the build (build/eelab-postgres.so) unless the caller named one.
[[maybe_unused]] const bool kModuleNamed = ::setenv("EELAB_POSTGRES_MODULE", EELAB_POSTGRES_MODULE_FILE, 0) == 0;
#endif

class StoreContract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::sqlite) {
      dir_.emplace();
      target_ = dir_->file("store.db");
    } else {
      const char* base = std::getenv("EELAB_TEST_PG_URL");
      if (!base || !*base)
        GTEST_SKIP() << "EELAB_TEST_PG_URL is not set, so the PostgreSQL backend is not tested here "
                        "(scripts/test-postgres.sh starts a throwaway server and sets it)";
      static std::atomic<int> counter{0};
      pg_base_ = base;
      pg_db_ = "eelab_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++);
      const auto [rc, out] = run_psql(pg_base_, "DROP DATABASE IF EXISTS " + pg_db_ + " WITH (FORCE)");
      ASSERT_EQ(rc, 0) << "EELAB_TEST_PG_URL=" << redacted_url(pg_base_)
                       << " is set, but its server cannot be used (psql exit " << rc << "): " << out;
      const auto [rc2, out2] = run_psql(pg_base_, "CREATE DATABASE " + pg_db_);
      ASSERT_EQ(rc2, 0) << "CREATE DATABASE " << pg_db_ << " on " << redacted_url(pg_base_) << ": " << out2;
      target_ = with_database(pg_base_, pg_db_);
    }
    open();
  }

  void TearDown() override {
    if (store) {
      store->flush();
      std::vector<std::string> problems;
      EXPECT_TRUE(store->integrity_check(&problems)) << (problems.empty() ? "" : problems.front());
      store.reset();
    }
    if (!pg_db_.empty()) {
      const auto [rc, out] = run_psql(pg_base_, "DROP DATABASE IF EXISTS " + pg_db_ + " WITH (FORCE)");
      EXPECT_EQ(rc, 0) << out;
    }
  }

  void open() {
    store.reset();
    try {
      store = open_store(target_);
    } catch (const OpenError& e) {
      FAIL() << "open_store(" << redacted_url(target_) << "): " << e.what() << " (reason " << to_string(e.reason())
             << ")";
    }
  }
  void reopen() {
    store->flush();
    open();
  }

  RunRecord make(const json& req, std::vector<std::string> tags = {}, std::string note = "") {
    return store->create_run(new_run(req, std::move(tags), std::move(note)));
  }
  void finish(const std::string& id, const std::string& result_json, RunState status = RunState::completed) {
    FinishRun f;
    f.status = status;
    f.result_json = result_json;
    store->finish_run(id, f).get();
  }

  std::optional<TempDir> dir_;
  std::string target_, pg_base_, pg_db_;
  std::unique_ptr<Store> store;
};

// Calls f, and waits for the future it returns: a backend may refuse bad input at once or in the
// future; the contract is the exception's type.
template <class E, class F>
std::optional<E> error_of(F&& f) {
  try {
    using R = decltype(f());
    if constexpr (std::is_void_v<R>) {
      f();
    } else {
      auto r = f();
      if constexpr (requires { r.get(); }) r.get();
    }
  } catch (const E& e) {
    return e;
  }
  return std::nullopt;
}
#define EXPECT_STORE_THROW(expr, E) EXPECT_TRUE((error_of<E>([&] { return expr; }))) << #expr " did not throw " #E

// "t3" (GCC 12 warns, wrongly, about "t" + std::to_string(3): -Wrestrict, its bug 105651).
std::string numbered(const char* prefix, int i) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%d", prefix, i);
  return buf;
}

std::string result_of(double distance, double time, double energy, std::optional<double> cot, double power = 2.7,
                      double speed = 0.5, double residual = 1e-8, const std::string& status = "completed") {
  return result_doc(distance, time, energy, cot, power, speed, residual, status).dump();
}

// ============================================================================================
TEST_P(StoreContract, DescribeNamesTheBackend) {
  const std::string d = store->describe();
  EXPECT_EQ(d.rfind(GetParam() == Backend::sqlite ? "SQLite" : "PostgreSQL", 0), 0u) << d;
}

TEST_P(StoreContract, CreateGetRunningFinishRoundTrip) {
  const json req = snake_request(12, "eel", 35.5, 90, 30, 2.5, "adams", 1e-7);
  NewRun in = new_run(req, {"paper", "eel"}, "first try");
  in.request_json = "{ \"robot\" : \"snake\",\n  \"snake\": {\"links\": 12} }";  // as sent, odd spacing
  in.idempotency_key = "key-1";
  in.created_at = parse_utc("2024-05-01T10:00:00.125Z").value();
  const RunRecord made = store->create_run(in);
  EXPECT_EQ(made.id.size(), 26u);  // a ULID
  EXPECT_EQ(made.status, RunState::queued);
  EXPECT_EQ(made.created_at, "2024-05-01T10:00:00.125Z");

  auto got = store->get_run(made.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->id, made.id);
  EXPECT_EQ(got->robot, "snake");
  EXPECT_EQ(got->status, RunState::queued);
  EXPECT_FALSE(got->started_at);
  EXPECT_FALSE(got->finished_at);
  EXPECT_EQ(got->request_json, in.request_json);
  EXPECT_EQ(got->normalized_request_json, in.normalized_request_json);
  EXPECT_EQ(got->request_hash, in.request_hash);
  EXPECT_EQ(got->version, in.version);
  EXPECT_EQ(got->tags, (std::vector<std::string>{"paper", "eel"}));
  EXPECT_EQ(got->note, "first try");
  EXPECT_EQ(got->idempotency_key, "key-1");
  EXPECT_FALSE(got->sweep_id);
  // The summary = the request's fields (snake_request's arguments above).
  EXPECT_EQ(got->summary.links, 12);
  EXPECT_EQ(got->summary.pattern, "eel");
  EXPECT_EQ(got->summary.alpha_deg, 35.5);
  EXPECT_EQ(got->summary.omega_deg_s, 90);
  EXPECT_EQ(got->summary.delta_deg, 30);
  EXPECT_EQ(got->summary.gamma_deg, 2.5);
  EXPECT_EQ(got->summary.solver_method, "adams");
  EXPECT_EQ(got->summary.rtol, 1e-7);
  EXPECT_FALSE(got->summary.tau_x_n);
  EXPECT_FALSE(got->summary.cot);
  EXPECT_FALSE(got->summary.distance_m);
  EXPECT_FALSE(got->result_json);
  EXPECT_EQ(got->sample_rows, 0);

  store->mark_running(made.id, *in.created_at + std::chrono::seconds(2)).get();
  got = store->get_run(made.id);
  EXPECT_EQ(got->status, RunState::running);
  EXPECT_EQ(got->started_at, "2024-05-01T10:00:02.125Z");

  const std::string result =
      result_doc(4.0, 7.5885, 20.8373, 0.0804946865668708, 2.7459, 0.52711, 3.37e-08).dump(3) + "\n";
  FinishRun fin;
  fin.status = RunState::completed;
  fin.result_json = result;
  fin.finished_at = *in.created_at + std::chrono::milliseconds(9001);
  store->finish_run(made.id, fin).get();

  got = store->get_run(made.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, RunState::completed);
  ASSERT_TRUE(got->result_json);
  EXPECT_EQ(*got->result_json, result);
  EXPECT_EQ(got->finished_at, "2024-05-01T10:00:09.126Z");
  EXPECT_EQ(got->message, "distance reached");  // the result's "message" (result_doc)
  EXPECT_EQ(got->summary.distance_m, 4.0);
  EXPECT_EQ(got->summary.time_s, 7.5885);
  EXPECT_EQ(got->summary.energy_j, 20.8373);
  EXPECT_EQ(got->summary.cot, 0.0804946865668708);
  EXPECT_EQ(got->summary.mean_power_w, 2.7459);
  EXPECT_EQ(got->summary.mean_speed_m_s, 0.52711);
  EXPECT_EQ(got->summary.energy_balance_residual, 3.37e-08);
  EXPECT_FALSE(store->get_samples(made.id));
  EXPECT_FALSE(store->get_run("01NOSUCHRUN000000000000000"));
  EXPECT_FALSE(store->get_samples("01NOSUCHRUN000000000000000"));

  // And the same after closing and opening the store again.
  reopen();
  got = store->get_run(made.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(*got->result_json, result);
  EXPECT_EQ(got->request_json, in.request_json);
  EXPECT_EQ(got->tags, (std::vector<std::string>{"paper", "eel"}));
}

TEST_P(StoreContract, RovSummaryAndTimeOrderedIds) {
  std::vector<std::string> ids;
  for (int i = 0; i < 40; ++i) ids.push_back(make(rov_request(1000 + i, "rk45", 1e-6)).id);
  for (std::size_t i = 1; i < ids.size(); ++i) EXPECT_LT(ids[i - 1], ids[i]);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
  const auto r = store->get_run(ids[7]);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->robot, "rov");
  EXPECT_EQ(r->summary.tau_x_n, 1007);  // rov_request(1000 + 7)
  EXPECT_EQ(r->summary.solver_method, "rk45");
  EXPECT_EQ(r->summary.rtol, 1e-6);
  EXPECT_FALSE(r->summary.links);
  EXPECT_FALSE(r->summary.pattern);
  EXPECT_FALSE(r->summary.alpha_deg);
}

TEST_P(StoreContract, ResultAndRequestDocumentsAreByteIdentical) {
  // Texts that a JSON re-serialisation (or jsonb) would change: key order, spacing, number
  // spellings, escapes, a trailing newline, a 17-digit double, an integer beyond 2^53.
  const std::vector<std::string> results = {
      "{\"status\":\"completed\",\"b\":1,\"a\":2}",
      "{ \"status\" : \"completed\" ,\n\t\"distance_m\" : 4.0 }\n",
      "{\"status\":\"completed\",\"time_s\":1E+2,\"energy_j\":0.1000000000000000055511151231257827,\"x\":-0}",
      "{\"status\":\"completed\",\"message\":\"caf\\u00e9 \\\"quoted\\\" \\/ caf\xC3\xA9\",\"n\":12345678901234567890}",
      "[1, 2, 3]",
      "{}",
  };
  std::vector<std::string> ids;
  for (const auto& text : results) {
    NewRun in = new_run(snake_request());
    in.request_json = "{\"robot\":\"snake\" ,\"z\":1,\"a\":[ ]}\n";
    const auto r = store->create_run(in);
    FinishRun f;
    f.result_json = text;
    store->finish_run(r.id, f).get();
    ids.push_back(r.id);
  }
  reopen();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto got = store->get_run(ids[i]);
    ASSERT_TRUE(got && got->result_json) << i;
    EXPECT_EQ(*got->result_json, results[i]) << i;
    EXPECT_EQ(got->request_json, "{\"robot\":\"snake\" ,\"z\":1,\"a\":[ ]}\n");
  }
  // The same bytes in list_runs with include=documents.
  RunQuery q;
  q.include_documents = true;
  q.sort = "id";
  const auto page = store->list_runs(q);
  ASSERT_EQ(page.items.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(page.items[i].id, ids[i]);
    ASSERT_TRUE(page.items[i].result_json);
    EXPECT_EQ(*page.items[i].result_json, results[i]);
    EXPECT_EQ(page.items[i].normalized_request_json, snake_request().dump());
  }
  // A sweep's spec is stored verbatim too.
  NewSweep sw;
  sw.spec_json = "{ \"vary\" : {\"gait.alpha_deg\":[10, 20]},\"base\":{} }\n";
  const auto s = store->create_sweep(sw);
  EXPECT_EQ(store->get_sweep(s.id)->spec_json, sw.spec_json);
}

TEST_P(StoreContract, SamplesRoundTripBitExact) {
  const auto run = make(snake_request());
  SampleTable t;
  t.columns = {"t_s",     "x_m",       "y_m",     "z_m",      "roll_rad",  "pitch_rad",
               "yaw_rad", "speed_m_s", "power_w", "energy_j", "distance_m"};
  std::uint64_t x = 0x9E3779B97F4A7C15ull;  // xorshift64: every bit pattern class, deterministic
  for (int i = 0; i < 1500 * 11; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    t.values.push_back(std::bit_cast<double>(x));  // raw bits: NaNs, subnormals, infinities included
  }
  const double specials[] = {-0.0,
                             0.0,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::bit_cast<double>(0x000FFFFFFFFFFFFFull),  // the largest subnormal
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::bit_cast<double>(0x7FF8000000ABCDEFull),  // quiet NaN with a payload
                             std::bit_cast<double>(0xFFF8000000000001ull),  // negative quiet NaN
                             std::bit_cast<double>(0x7FF0000000000001ull),  // signalling NaN
                             0.1,
                             1.0 / 3.0};
  for (std::size_t i = 0; i < std::size(specials); ++i) t.values[i * 13] = specials[i];
  FinishRun fin;
  fin.result_json = result_of(4, 7, 20, 0.08);
  fin.samples = t;
  store->finish_run(run.id, fin).get();

  for (int pass = 0; pass < 2; ++pass) {
    SCOPED_TRACE(pass == 0 ? "as written" : "after reopening");
    const auto back = store->get_samples(run.id);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->columns, t.columns);
    ASSERT_EQ(back->values.size(), t.values.size());
    EXPECT_EQ(std::memcmp(back->values.data(), t.values.data(), t.values.size() * sizeof(double)), 0);
    for (std::size_t i = 0; i < std::size(specials); ++i)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(back->values[i * 13]), std::bit_cast<std::uint64_t>(specials[i])) << i;
    EXPECT_EQ(back->rows(), 1500u);
    EXPECT_EQ(store->get_run(run.id)->sample_rows, 1500);
    reopen();
  }
  // A run finished without samples has none; one column and one row round-trips too.
  const auto plain = make(snake_request());
  finish(plain.id, result_of(4, 7, 20, 0.08));
  EXPECT_FALSE(store->get_samples(plain.id));
  EXPECT_EQ(store->get_run(plain.id)->sample_rows, 0);
  const auto tiny = make(snake_request());
  FinishRun one;
  one.samples = SampleTable{{"t_s"}, {-0.0}};
  store->finish_run(tiny.id, one).get();
  const auto t1 = store->get_samples(tiny.id);
  ASSERT_TRUE(t1);
  ASSERT_EQ(t1->values.size(), 1u);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(t1->values[0]), std::bit_cast<std::uint64_t>(-0.0));
}

TEST_P(StoreContract, IdempotencyKeyConflictCarriesTheExistingRun) {
  NewRun in = new_run(snake_request());
  in.idempotency_key = "client-42";
  const auto first = store->create_run(in);
  NewRun other = new_run(rov_request());
  other.idempotency_key = "client-42";
  other.request_hash = "fedcba9876543210";
  try {
    store->create_run(other);
    ADD_FAILURE() << "a second create with the same key succeeded";
  } catch (const IdempotencyConflict& e) {
    EXPECT_EQ(e.existing().id, first.id);
    EXPECT_EQ(e.existing().idempotency_key, "client-42");
    EXPECT_EQ(e.existing().request_hash, "0123456789abcdef");  // new_run()'s, not other's
    EXPECT_EQ(e.existing().robot, "snake");
  }
  EXPECT_STORE_THROW(store->submit_run(other), IdempotencyConflict);
  EXPECT_STORE_THROW(store->submit_run(other), ConflictError);  // an IdempotencyConflict is a ConflictError
  in.idempotency_key = "client-43";
  EXPECT_NE(store->create_run(in).id, first.id);
  in.idempotency_key.reset();  // no key: never a conflict
  store->create_run(in);
  store->create_run(in);
  EXPECT_EQ(store->list_runs({}).total, 4);  // first, client-43 and two without a key
}

TEST_P(StoreContract, ConcurrentCreatesWithOneKeyMakeOneRun) {
  constexpr int kThreads = 4, kPerThread = 10;
  std::vector<std::thread> threads;
  std::atomic<int> created{0}, conflicts{0}, other{0};
  std::mutex m;
  std::set<std::string> ids_seen;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        NewRun in = new_run(snake_request(2 + t));
        in.idempotency_key = "shared-" + std::to_string(i);
        try {
          const auto r = store->create_run(in);
          ++created;
          std::lock_guard lock(m);
          ids_seen.insert(r.id);
        } catch (const IdempotencyConflict& e) {
          ++conflicts;
          std::lock_guard lock(m);
          ids_seen.insert(e.existing().id);
        } catch (...) {
          ++other;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(created.load(), kPerThread);  // one run per key
  EXPECT_EQ(conflicts.load(), (kThreads - 1) * kPerThread);
  EXPECT_EQ(ids_seen.size(), static_cast<std::size_t>(kPerThread));  // every conflict named the winner
  EXPECT_EQ(store->list_runs({}).total, kPerThread);
}

TEST_P(StoreContract, StateTransitionsAndTheirErrors) {
  const std::string missing = "01NOSUCHRUN000000000000000";
  FinishRun done;
  done.result_json = result_of(4, 7, 20, 0.08);

  // queued -> running -> each terminal state; and queued -> each terminal state directly.
  const RunState terminal[] = {RunState::completed, RunState::time_limit, RunState::diverged, RunState::cancelled,
                               RunState::failed};
  for (const RunState s : terminal) {
    for (const bool via_running : {true, false}) {
      SCOPED_TRACE(std::string(to_string(s)) + (via_running ? " via running" : " from queued"));
      const auto r = make(snake_request());
      if (via_running) store->mark_running(r.id).get();
      FinishRun f;
      f.status = s;
      f.message = "because";
      store->finish_run(r.id, f).get();
      const auto got = store->get_run(r.id);
      EXPECT_EQ(got->status, s);
      EXPECT_EQ(got->message, "because");
      EXPECT_FALSE(got->result_json);  // finished without a document
      EXPECT_TRUE(got->finished_at);
      EXPECT_EQ(got->started_at.has_value(), via_running);
      // A finished run stays finished.
      EXPECT_STORE_THROW(store->finish_run(r.id, done), ConflictError);
      EXPECT_STORE_THROW(store->mark_running(r.id), ConflictError);
      EXPECT_EQ(store->get_run(r.id)->status, s);
    }
  }
  const auto r = make(snake_request());
  store->mark_running(r.id).get();
  EXPECT_STORE_THROW(store->mark_running(r.id), ConflictError);  // running is not queued
  EXPECT_EQ(store->get_run(r.id)->status, RunState::running);
  EXPECT_STORE_THROW(store->mark_running(missing), NotFoundError);
  EXPECT_STORE_THROW(store->finish_run(missing, done), NotFoundError);
  const auto nf = error_of<NotFoundError>([&] { return store->mark_running(missing); });
  ASSERT_TRUE(nf);
  EXPECT_EQ(nf->kind(), "run");
  EXPECT_EQ(nf->id(), missing);
  for (const RunState s : {RunState::queued, RunState::running}) {
    FinishRun f;
    f.status = s;
    const auto e = error_of<ValidationError>([&] { return store->finish_run(r.id, f); });
    ASSERT_TRUE(e) << to_string(s);
    EXPECT_EQ(e->field(), "status");
  }
  EXPECT_EQ(store->get_run(r.id)->status, RunState::running);
  store->finish_run(r.id, done).get();
  EXPECT_EQ(store->get_run(r.id)->status, RunState::completed);
  EXPECT_EQ(store->get_run(r.id)->message, "distance reached");  // from the result, no message given
}

TEST_P(StoreContract, TagsAndNotePatch) {
  const auto a = make(snake_request(), {"paper", "fig3"}, "keep me");
  const auto b = make(snake_request(), {"paper2"});
  RunPatch p;
  p.tags = std::vector<std::string>{"paper", "final", "paper", "Final"};  // the repeated one is dropped
  p.note = "the good one";
  const auto patched = store->patch_run(b.id, p);
  EXPECT_EQ(patched.tags, (std::vector<std::string>{"paper", "final", "Final"}));
  EXPECT_EQ(patched.note, "the good one");
  EXPECT_EQ(store->get_run(b.id)->tags, patched.tags);
  EXPECT_EQ(store->get_run(b.id)->note, "the good one");

  RunPatch note_only;
  note_only.note = "";
  EXPECT_EQ(store->patch_run(b.id, note_only).tags, (std::vector<std::string>{"paper", "final", "Final"}));
  EXPECT_EQ(store->get_run(b.id)->note, "");
  RunPatch tags_only;
  tags_only.tags = std::vector<std::string>{};
  const auto cleared = store->patch_run(a.id, tags_only);
  EXPECT_TRUE(cleared.tags.empty());
  EXPECT_EQ(cleared.note, "keep me");
  RunPatch nothing;
  EXPECT_EQ(store->patch_run(a.id, nothing).note, "keep me");
  EXPECT_STORE_THROW(store->patch_run("01NOSUCHRUN000000000000000", p), NotFoundError);

  // Bad patches are refused whole: the run keeps what it had.
  auto patch_field = [&](RunPatch bad) -> std::string {
    const auto e = error_of<ValidationError>([&] { return store->patch_run(b.id, bad); });
    return e ? e->field() : "(accepted)";
  };
  RunPatch long_tag;
  long_tag.tags = std::vector<std::string>{"ok", std::string(65, 'a')};
  long_tag.note = "must not be written";
  EXPECT_EQ(patch_field(long_tag), "tags[1]");
  RunPatch ctl;
  ctl.tags = std::vector<std::string>{"tab\there"};
  EXPECT_EQ(patch_field(ctl), "tags[0]");
  RunPatch empty_tag;
  empty_tag.tags = std::vector<std::string>{""};
  EXPECT_EQ(patch_field(empty_tag), "tags[0]");
  RunPatch many;
  many.tags = std::vector<std::string>{};
  for (int i = 0; i < 33; ++i) many.tags->push_back(numbered("t", i));
  EXPECT_EQ(patch_field(many), "tags");
  RunPatch long_note;
  long_note.note = std::string(10'001, 'n');
  EXPECT_EQ(patch_field(long_note), "note");
  RunPatch bad_utf8;
  bad_utf8.note = std::string("caf\xC3", 4);
  EXPECT_EQ(patch_field(bad_utf8), "note");
  const auto after = store->get_run(b.id);
  EXPECT_EQ(after->tags, (std::vector<std::string>{"paper", "final", "Final"}));
  EXPECT_EQ(after->note, "");

  // The limits themselves are accepted: 32 tags of 64 bytes, a 10 000-byte note, UTF-8.
  RunPatch full;
  full.tags = std::vector<std::string>{};
  for (int i = 0; i < 32; ++i) full.tags->push_back(std::string(62, 'x') + std::to_string(10 + i));
  full.note = std::string(9'998, 'n') + "\xC3\xA9";
  const auto big = store->patch_run(b.id, full);
  EXPECT_EQ(big.tags, *full.tags);
  EXPECT_EQ(big.note, *full.note);
  reopen();
  EXPECT_EQ(store->get_run(b.id)->tags, *full.tags);
  EXPECT_EQ(store->get_run(b.id)->note, *full.note);
}

TEST_P(StoreContract, ValidationErrorsNameTheFieldAndStoreNothing) {
  auto field_of = [&](NewRun in) -> std::string {
    const auto e = error_of<ValidationError>([&] { return store->submit_run(std::move(in)); });
    return e ? e->field() : "(accepted)";
  };
  EXPECT_EQ(field_of(new_run(snake_request(), {"ok", std::string(65, 'a')})), "tags[1]");
  EXPECT_EQ(field_of(new_run(snake_request(), {"ok", "tab\there"})), "tags[1]");
  EXPECT_EQ(field_of(new_run(snake_request(), {}, std::string(10'001, 'n'))), "note");
  EXPECT_EQ(field_of(new_run(snake_request(), {}, std::string("caf\xC3", 4))), "note");
  NewRun bad_json = new_run(snake_request());
  bad_json.normalized_request_json = "{not json";
  EXPECT_EQ(field_of(bad_json), "normalized_request");
  // Which robots exist is the registry's (at the API); the store takes any name of 1 to 64 bytes.
  EXPECT_EQ(field_of(new_run(json{{"robot", ""}})), "normalized_request.robot");
  EXPECT_EQ(field_of(new_run(json{{"robot", std::string(65, 'r')}})), "normalized_request.robot");
  EXPECT_EQ(field_of(new_run(json{{"solver", json::object()}})), "normalized_request.robot");
  NewRun empty_key = new_run(snake_request());
  empty_key.idempotency_key = "";
  EXPECT_EQ(field_of(empty_key), "idempotency_key");
  NewRun no_sweep = new_run(snake_request());
  no_sweep.sweep_id = "01NOSUCHSWEEP0000000000000";
  const auto nf = error_of<NotFoundError>([&] { return store->submit_run(no_sweep); });
  ASSERT_TRUE(nf);
  EXPECT_EQ(nf->kind(), "sweep");
  EXPECT_EQ(store->list_runs({}).total, 0);

  const auto run = make(snake_request());
  FinishRun fin;
  fin.result_json = "[1, 2";
  const auto bad_result = error_of<ValidationError>([&] { return store->finish_run(run.id, fin); });
  ASSERT_TRUE(bad_result);
  fin.result_json.clear();
  fin.samples = SampleTable{{"a", "b", "c"}, {1, 2, 3, 4}};  // 4 values for 3 columns
  const auto bad_samples = error_of<ValidationError>([&] { return store->finish_run(run.id, fin); });
  ASSERT_TRUE(bad_samples);
  EXPECT_EQ(bad_samples->field(), "samples.values");
  // Nothing of the refused writes: still queued, no samples; one run in all.
  EXPECT_EQ(store->get_run(run.id)->status, RunState::queued);
  EXPECT_FALSE(store->get_samples(run.id));
  EXPECT_EQ(store->list_runs({}).total, 1);

  NewSweep bad_sweep;
  bad_sweep.spec_json = "{";
  EXPECT_STORE_THROW(store->create_sweep(bad_sweep), ValidationError);
  bad_sweep.spec_json = "{}";
  bad_sweep.total = -1;
  EXPECT_STORE_THROW(store->create_sweep(bad_sweep), ValidationError);
  EXPECT_TRUE(store->list_sweeps().empty());
}

// Store::subscribe: the committed status changes of a run and a sweep's counts reach a
// subscriber (SQLite in-process after the commit; PostgreSQL through LISTEN/NOTIFY), and a
// rolled-back (refused) change does not.
TEST_P(StoreContract, SubscribersHearCommittedStatusChanges) {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::string> heard;  // "run <id> <status>", "sweep <id> <status>"
  auto token = store->subscribe([&](const StoreEvent& e) {
    if (e.kind == StoreEvent::Kind::resync) return;
    std::lock_guard lock(m);
    heard.push_back(std::string(e.kind == StoreEvent::Kind::run ? "run " : "sweep ") + e.id + " " + e.status);
    cv.notify_all();
  });
  if (GetParam() == Backend::postgresql) std::this_thread::sleep_for(std::chrono::milliseconds(300));  // LISTEN
  const RunRecord run = make(snake_request());
  store->mark_running(run.id).get();
  EXPECT_STORE_THROW(store->mark_running(run.id), ConflictError);  // refused: nothing to hear
  finish(run.id, result_of(4, 7, 20, 0.08));
  NewSweep ns;
  ns.spec_json = "{}";
  ns.total = 2;
  const SweepRecord sweep = store->create_sweep(ns);
  SweepUpdate u;
  u.done_add = 1;
  store->update_sweep(sweep.id, u).get();
  const std::string want_last = "sweep " + sweep.id;
  std::unique_lock lock(m);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] {
    return std::any_of(heard.begin(), heard.end(), [&](const std::string& h) { return h.rfind(want_last, 0) == 0; });
  })) << "no sweep event";
  std::vector<std::string> of_run;
  for (const auto& h : heard)
    if (h.rfind("run " + run.id, 0) == 0) of_run.push_back(h);
  // SQLite publishes the changes of a run it runs (running, the end); PostgreSQL every status
  // a row takes, the insert (queued) included.
  std::vector<std::string> want = {"run " + run.id + " running", "run " + run.id + " completed"};
  if (GetParam() == Backend::postgresql) want.insert(want.begin(), "run " + run.id + " queued");
  EXPECT_EQ(of_run, want);
  token.reset();
}

// Issue 12: runs.robot is text, not a fixed list (schema step 5 of SQLite, 3 of PostgreSQL).
TEST_P(StoreContract, AnyRobotNameOfOneTo64BytesIsStored) {
  const RunRecord eel = make(json{{"robot", "eel"}});
  const RunRecord longest = make(json{{"robot", std::string(64, 'r')}});
  EXPECT_EQ(store->get_run(eel.id)->robot, "eel");
  EXPECT_EQ(store->get_run(longest.id)->robot, std::string(64, 'r'));
  // (The list filter ?robot= still takes snake and rov only: db/internal/query_plan.cpp.)
  const RunPage page = store->list_runs({});
  ASSERT_EQ(page.total, 2);
  EXPECT_EQ(page.items.at(0).robot, std::string(64, 'r'));  // newest first
  EXPECT_EQ(page.items.at(1).robot, "eel");
}

TEST_P(StoreContract, DeletePurgesTheRunAndOnlyIt) {
  const auto run = make(snake_request(), {"x", "y"}, "gone soon");
  const auto keep = make(snake_request(), {"x"});
  FinishRun fin;
  fin.result_json = result_of(4, 7, 20, 0.08);
  fin.samples = SampleTable{{"t_s", "x_m"}, {0, 0, 1, 0.5}};
  store->finish_run(run.id, fin).get();
  store->finish_run(keep.id, fin).get();
  const auto queued = make(snake_request(), {"x"});
  EXPECT_TRUE(store->delete_run(run.id));
  EXPECT_FALSE(store->delete_run(run.id));
  EXPECT_FALSE(store->delete_run("01NOSUCHRUN000000000000000"));
  EXPECT_FALSE(store->get_run(run.id));
  EXPECT_FALSE(store->get_samples(run.id));
  EXPECT_TRUE(store->delete_run(queued.id));  // a queued run too
  RunQuery q;
  q.tag = "x";
  const auto page = store->list_runs(q);
  ASSERT_EQ(page.total, 1);
  EXPECT_EQ(page.items[0].id, keep.id);
  q.tag = "y";
  EXPECT_EQ(store->list_runs(q).total, 0);
  RunQuery text;
  text.text = "gone soon";
  EXPECT_EQ(store->list_runs(text).total, 0);
  const auto kept = store->get_samples(keep.id);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->values, (std::vector<double>{0, 0, 1, 0.5}));
  EXPECT_STORE_THROW(store->patch_run(run.id, RunPatch{}), NotFoundError);
  EXPECT_STORE_THROW(store->mark_running(run.id), NotFoundError);
  reopen();
  EXPECT_FALSE(store->get_run(run.id));
  EXPECT_EQ(store->list_runs({}).total, 1);
}

TEST_P(StoreContract, MarkUnfinishedAsCancelledAfterReopening) {
  const auto queued = make(snake_request());
  const auto running = make(snake_request());
  const auto done = make(snake_request());
  store->mark_running(running.id).get();
  finish(done.id, result_of(4, 7, 20, 0.08));
  NewSweep sw;
  sw.spec_json = R"({"base":{},"vary":{}})";
  sw.total = 3;
  sw.status = SweepState::running;
  const auto sweep = store->create_sweep(sw);
  sw.status = SweepState::queued;
  const auto sweep_q = store->create_sweep(sw);
  sw.status = SweepState::completed;
  const auto sweep_done = store->create_sweep(sw);

  reopen();
  const auto n = store->mark_unfinished_as_cancelled(parse_utc("2024-06-01T00:00:00Z").value());
  EXPECT_EQ(n.runs, 2);    // queued + running
  EXPECT_EQ(n.sweeps, 2);  // running + queued
  for (const auto& id : {queued.id, running.id}) {
    const auto r = store->get_run(id);
    EXPECT_EQ(r->status, RunState::cancelled);
    EXPECT_EQ(r->finished_at, "2024-06-01T00:00:00.000Z");
    EXPECT_NE(r->message.find("cancelled"), std::string::npos) << r->message;
  }
  EXPECT_EQ(store->get_run(done.id)->status, RunState::completed);
  EXPECT_EQ(store->get_sweep(sweep.id)->status, SweepState::cancelled);
  EXPECT_EQ(store->get_sweep(sweep_q.id)->status, SweepState::cancelled);
  EXPECT_NE(store->get_sweep(sweep.id)->message.find("server stopped"), std::string::npos);
  EXPECT_EQ(store->get_sweep(sweep_done.id)->status, SweepState::completed);
  const auto again = store->mark_unfinished_as_cancelled();
  EXPECT_EQ(again.runs, 0);
  EXPECT_EQ(again.sweeps, 0);
}

TEST_P(StoreContract, ProgressIsShownWhileRunningAndDropped) {
  const auto run = make(snake_request());
  const auto other = make(snake_request());
  store->update_progress(run.id, RunProgress{1.5, 0.4, 3.0, 0.1});
  EXPECT_FALSE(store->get_run(run.id)->progress);  // queued: no progress shown
  store->mark_running(run.id).get();
  store->mark_running(other.id).get();
  store->update_progress(run.id, RunProgress{2.5, 0.75, 6.25, 0.25});
  auto r = store->get_run(run.id);
  ASSERT_TRUE(r->progress);
  EXPECT_EQ(r->progress->sim_time_s, 2.5);
  EXPECT_EQ(r->progress->distance_m, 0.75);
  EXPECT_EQ(r->progress->energy_j, 6.25);
  EXPECT_EQ(r->progress->fraction, 0.25);
  EXPECT_FALSE(store->get_run(other.id)->progress);                 // never reported
  store->update_progress(run.id, RunProgress{3.0, 1.0, 7.0, 0.5});  // replaces
  EXPECT_EQ(store->get_run(run.id)->progress->fraction, 0.5);
  RunQuery q;
  q.status = "running";
  q.sort = "id";
  const auto page = store->list_runs(q);
  ASSERT_EQ(page.items.size(), 2u);
  const auto& listed = page.items[0].id == run.id ? page.items[0] : page.items[1];
  ASSERT_TRUE(listed.progress);
  EXPECT_EQ(listed.progress->distance_m, 1.0);
  store->update_progress("01NOSUCHRUN000000000000000", RunProgress{1, 1, 1, 1});  // ignored
  finish(run.id, result_of(4, 7, 20, 0.08));
  EXPECT_FALSE(store->get_run(run.id)->progress);
  store->update_progress(run.id, RunProgress{9, 9, 9, 0.9});  // late report after the finish
  EXPECT_FALSE(store->get_run(run.id)->progress);
  store->update_progress(other.id, RunProgress{1, 2, 3, 0.4});
  EXPECT_TRUE(store->get_run(other.id)->progress);
  EXPECT_TRUE(store->delete_run(other.id));  // with its progress
  EXPECT_FALSE(store->get_run(other.id));
  RunQuery running;
  running.status = "running";
  EXPECT_EQ(store->list_runs(running).total, 0);
}

TEST_P(StoreContract, FlushMakesQueuedWritesVisible) {
  std::vector<std::string> ids;
  for (int i = 0; i < 60; ++i) ids.push_back(make(snake_request()).id);
  std::vector<std::future<void>> pending;
  for (const auto& id : ids) pending.push_back(store->mark_running(id));  // not waited for
  store->flush();
  RunQuery q;
  q.status = "running";
  EXPECT_EQ(store->list_runs(q).total, 60);
  for (auto& f : pending) f.get();
}

TEST_P(StoreContract, SweepsCreateUpdateListAndReports) {
  NewSweep in;
  in.spec_json = R"({"base":{"robot":"snake"},"vary":{"gait.alpha_deg":[10,20,30]}})";
  in.total = 3;
  in.created_at = parse_utc("2024-03-01T08:00:00.250Z").value();
  const auto sw = store->create_sweep(in);
  EXPECT_EQ(sw.status, SweepState::queued);
  EXPECT_EQ(sw.created_at, "2024-03-01T08:00:00.250Z");
  EXPECT_EQ(sw.total, 3);
  EXPECT_EQ(sw.done, 0);
  EXPECT_EQ(sw.failed, 0);
  NewRun run = new_run(snake_request());
  run.sweep_id = sw.id;
  const auto r1 = store->create_run(run);
  store->create_run(run);
  store->create_run(new_run(snake_request()));

  SweepUpdate u;
  u.status = SweepState::running;
  u.done_add = 1;
  store->update_sweep(sw.id, u).get();
  SweepUpdate v;
  v.done_add = 1;
  v.failed_add = 1;
  store->update_sweep(sw.id, v).get();
  auto got = store->get_sweep(sw.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, SweepState::running);
  EXPECT_EQ(got->done, 2);
  EXPECT_EQ(got->failed, 1);
  EXPECT_EQ(got->total, 3);
  EXPECT_EQ(got->spec_json, in.spec_json);
  SweepUpdate set;
  set.done = 0;
  set.status = SweepState::completed;
  store->update_sweep(sw.id, set).get();
  got = store->get_sweep(sw.id);
  EXPECT_EQ(got->done, 0);
  EXPECT_EQ(got->failed, 1);  // not set: kept
  EXPECT_EQ(got->status, SweepState::completed);
  EXPECT_STORE_THROW(store->update_sweep("01NOSUCHSWEEP0000000000000", v), NotFoundError);
  EXPECT_FALSE(store->get_sweep("01NOSUCHSWEEP0000000000000"));
  SweepUpdate negative;
  negative.done = -1;
  EXPECT_STORE_THROW(store->update_sweep(sw.id, negative), ValidationError);

  RunQuery q;
  q.sweep_id = sw.id;
  EXPECT_EQ(store->list_runs(q).total, 2);
  EXPECT_EQ(store->get_run(r1.id)->sweep_id, sw.id);

  // The message: empty until set, kept by updates that do not set it.
  EXPECT_EQ(got->message, "");
  SweepUpdate why;
  why.status = SweepState::failed;
  why.message = "the disk is full";
  store->update_sweep(sw.id, why).get();
  SweepUpdate count;
  count.done_add = 1;
  store->update_sweep(sw.id, count).get();
  EXPECT_EQ(store->get_sweep(sw.id)->message, "the disk is full");
  EXPECT_EQ(store->get_sweep(sw.id)->done, 1);

  // Reports: none until put, replaced by the next, refused when not JSON or no sweep.
  EXPECT_FALSE(store->get_sweep_report(sw.id));
  store->put_sweep_report(sw.id, R"({"claims":[1]})").get();
  store->put_sweep_report(sw.id, R"({"claims":[1,2],"note":"caf\u00e9"})").get();
  EXPECT_EQ(json::parse(*store->get_sweep_report(sw.id)), json::parse(R"({"claims":[1,2],"note":"caf\u00e9"})"));
  EXPECT_STORE_THROW(store->put_sweep_report(sw.id, "{not json"), ValidationError);
  EXPECT_STORE_THROW(store->put_sweep_report("01NOSUCHSWEEP0000000000000", "{}"), NotFoundError);
  EXPECT_FALSE(store->get_sweep_report("01NOSUCHSWEEP0000000000000"));
  reopen();
  EXPECT_EQ(json::parse(*store->get_sweep_report(sw.id)), json::parse(R"({"claims":[1,2],"note":"caf\u00e9"})"));

  // list_sweeps: newest first, at most `limit`.
  std::vector<std::string> ids = {sw.id};
  for (int i = 1; i <= 4; ++i) {
    NewSweep s;
    s.spec_json = "{\"i\":" + std::to_string(i) + "}";
    s.total = i;
    s.created_at = *in.created_at + std::chrono::hours(i);
    ids.push_back(store->create_sweep(s).id);
  }
  const auto all = store->list_sweeps();
  ASSERT_EQ(all.size(), 5u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].id, ids[ids.size() - 1 - i]) << i;
  const auto two = store->list_sweeps(2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].id, ids[4]);
  EXPECT_EQ(two[1].id, ids[3]);
  EXPECT_EQ(two[0].total, 4);
  EXPECT_STORE_THROW(store->list_sweeps(0), QueryError);
}

TEST_P(StoreContract, SweepCountsAddAtomicallyFromSeveralThreads) {
  NewSweep in;
  in.spec_json = "{}";
  in.total = 1000;
  const auto sw = store->create_sweep(in);
  constexpr int kThreads = 4, kPerThread = 50;
  std::vector<std::thread> threads;
  std::atomic<int> errors{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::vector<std::future<void>> futures;
      for (int i = 0; i < kPerThread; ++i) {
        SweepUpdate u;
        u.done_add = 1;
        u.failed_add = i % 5 == 0 ? 1 : 0;
        if (t == 0 && i == kPerThread / 2) u.status = SweepState::running;  // a status change among the adds
        futures.push_back(store->update_sweep(sw.id, u));
        if (i % 2 == 0) (void)store->get_sweep(sw.id);  // reads interleaved with the writes
      }
      for (auto& f : futures) {
        try {
          f.get();
        } catch (...) {
          ++errors;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  const auto got = store->get_sweep(sw.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->done, kThreads * kPerThread);          // 200 adds of 1
  EXPECT_EQ(got->failed, kThreads * (kPerThread / 5));  // i = 0, 5, ..., 45: 10 per thread
  EXPECT_EQ(got->status, SweepState::running);
  EXPECT_EQ(got->total, 1000);
}

// --- list_runs against an independent reference ------------------------------------------------

using Key = std::variant<std::int64_t, double, std::string>;

struct Ref {
  std::string id, robot, status, created_at;
  std::optional<std::string> started_at, finished_at, sweep_id, pattern, solver_method;
  std::optional<std::int64_t> links;
  std::map<std::string, std::optional<double>> num;  // every numeric summary field but links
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
  std::optional<double> number(const std::string& f) const {
    if (f == "links") return links ? std::optional<double>(static_cast<double>(*links)) : std::nullopt;
    return num.at(f);
  }
};

// The sortable and range fields as db/store.hpp's users know them (written out here, not read
// from the store; the test checks the store's whitelist against them).
const std::vector<std::string> kSortFields = {
    "id",          "created_at", "started_at", "finished_at",  "links",          "alpha_deg",
    "omega_deg_s", "delta_deg",  "gamma_deg",  "tau_x_n",      "rtol",           "distance_m",
    "time_s",      "energy_j",   "cot",        "mean_power_w", "mean_speed_m_s", "energy_balance_residual"};
const std::vector<std::string> kRangeFields(kSortFields.begin() + 4, kSortFields.end());
const std::vector<std::string> kResultFields = {
    "distance_m", "time_s", "energy_j", "cot", "mean_power_w", "mean_speed_m_s", "energy_balance_residual"};

std::string lower(std::string s) {
  for (auto& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}
bool has_text(const Ref& r, const std::string& needle) {
  if (lower(r.note).find(lower(needle)) != std::string::npos) return true;
  for (const auto& tag : r.tags)
    if (lower(tag).find(lower(needle)) != std::string::npos) return true;
  return false;
}
bool has_tag(const Ref& r, const std::string& tag) {
  return std::find(r.tags.begin(), r.tags.end(), tag) != r.tags.end();
}

// A data set of `n` runs with every kind of NULL and many ties; its reference rows in `refs`.
struct Corpus {
  std::vector<Ref> refs;
  std::string sweep_a, sweep_b;
  Timestamp base = parse_utc("2024-01-01T00:00:00Z").value();
};

Corpus seed(Store& store, int n, std::uint64_t rng_seed) {
  Corpus c;
  std::mt19937_64 rng(rng_seed);
  auto pick = [&](int k) { return static_cast<int>(rng() % static_cast<std::uint64_t>(k)); };
  NewSweep sw;
  sw.spec_json = "{}";
  c.sweep_a = store.create_sweep(sw).id;
  c.sweep_b = store.create_sweep(sw).id;
  const char* kTags[] = {"paper", "fig3", "fig4", "eel-study", "Baseline", "50%_off"};
  const char* kMethods[] = {"bdf", "adams", "rk45"};
  std::vector<Timestamp> times(static_cast<std::size_t>(n));
  std::vector<std::future<RunRecord>> created;
  c.refs.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Ref& r = c.refs[static_cast<std::size_t>(i)];
    const bool snake = pick(10) < 7;
    const std::string method = kMethods[pick(3)];
    const double rtol = pick(2) ? 1e-6 : 1e-8;
    const bool no_rtol = pick(10) == 0;  // a request without solver.rtol: rtol NULL
    json req;
    if (snake) {
      r.links = 3 + pick(6);
      r.pattern = pick(2) ? "lateral" : "eel";
      const double alpha = 20 + 5 * pick(4), omega = 60 + 15 * pick(5), delta = 40 + pick(3) * 10,
                   gamma = pick(4) == 0 ? -5.0 : 0.0;
      req = snake_request(*r.links, *r.pattern, alpha, omega, delta, gamma, method, rtol);
      r.num["alpha_deg"] = alpha, r.num["omega_deg_s"] = omega, r.num["delta_deg"] = delta, r.num["gamma_deg"] = gamma;
      r.num["tau_x_n"] = std::nullopt;
    } else {
      const double tau = 1000.0 * (1 + pick(3)) * (pick(5) == 0 ? -1 : 1);
      req = rov_request(tau, method, rtol);
      for (const char* f : {"alpha_deg", "omega_deg_s", "delta_deg", "gamma_deg"}) r.num[f] = std::nullopt;
      r.num["tau_x_n"] = tau;
    }
    r.robot = snake ? "snake" : "rov";
    r.pattern = snake ? r.pattern : std::nullopt;
    r.solver_method = method;
    r.num["rtol"] = rtol;
    if (no_rtol) {
      req["solver"].erase("rtol");
      r.num["rtol"] = std::nullopt;
    }
    for (const auto& t : kTags)
      if (pick(4) == 0) r.tags.push_back(t);
    if (pick(3) == 0) r.note = "Run " + std::to_string(i) + " about Keyword" + std::to_string(i % 7);
    if (i % 11 == 0) r.note += " progress 50%_x";
    if (i % 13 == 0) r.note += " 50 percent";
    const int s = pick(10);
    if (s < 2) r.sweep_id = c.sweep_a;
    else if (s < 3) r.sweep_id = c.sweep_b;
    // Every fifth run shares the previous run's millisecond: ties in created_at (broken by id).
    times[static_cast<std::size_t>(i)] =
        (i % 5 == 3) ? times[static_cast<std::size_t>(i - 1)]
                     : c.base + std::chrono::seconds(60 * i) + std::chrono::milliseconds(pick(1000));
    NewRun in = new_run(req, r.tags, r.note);
    in.sweep_id = r.sweep_id;
    in.created_at = times[static_cast<std::size_t>(i)];
    r.created_at = format_utc(*in.created_at);
    created.push_back(store.submit_run(std::move(in)));
  }
  for (int i = 0; i < n; ++i) c.refs[static_cast<std::size_t>(i)].id = created[static_cast<std::size_t>(i)].get().id;

  std::vector<std::future<void>> writes;
  for (int i = 0; i < n; ++i) {
    Ref& r = c.refs[static_cast<std::size_t>(i)];
    for (const auto& f : kResultFields) r.num[f] = std::nullopt;
    const int s = pick(20);
    if (s < 3) {
      r.status = "queued";
      continue;
    }
    // Started 5 s after creation, or at the same millisecond as the previous started run.
    const auto started = times[static_cast<std::size_t>(i)] + std::chrono::seconds(5);
    r.started_at = format_utc(started);
    writes.push_back(store.mark_running(r.id, started));
    if (s < 5) {
      r.status = "running";
      continue;
    }
    FinishRun fin;
    fin.status = s < 14   ? RunState::completed
                 : s < 16 ? RunState::time_limit
                 : s < 18 ? RunState::diverged
                          : RunState::failed;
    r.status = to_string(fin.status);
    const double t = 2 + pick(40) * 0.5;  // many ties
    fin.finished_at = started + std::chrono::milliseconds(static_cast<long>(t * 1000));
    r.finished_at = format_utc(*fin.finished_at);
    if (fin.status != RunState::failed) {
      const double distance = fin.status == RunState::completed ? 4.0 : 0.25 * pick(16);
      const std::optional<double> cot = pick(6) == 0 ? std::nullopt : std::optional<double>(pick(20) * 0.05);
      const double energy = 1 + pick(5000) * 1.5, power = energy / t, speed = 0.05 + pick(30) * 0.05,
                   residual = pick(2) ? 1e-9 * pick(100) : -1e-10 * pick(10);
      fin.result_json = result_doc(distance, t, energy, cot, power, speed, residual, r.status).dump();
      r.num["distance_m"] = distance, r.num["time_s"] = t, r.num["energy_j"] = energy, r.num["cot"] = cot;
      r.num["mean_power_w"] = power, r.num["mean_speed_m_s"] = speed, r.num["energy_balance_residual"] = residual;
    } else {
      fin.message = "exception in solver";
    }
    writes.push_back(store.finish_run(r.id, fin));
  }
  for (auto& w : writes) w.get();
  return c;
}

using Pred = std::function<bool(const Ref&)>;

// The reference answer: filter, then order by value (non-NULL first, in either direction), ties
// by id in the same direction; NULLs by id.
std::vector<std::string> reference(const Corpus& c, const Pred& keep, const std::string& sort) {
  const bool desc = !sort.empty() && sort[0] == '-';
  const std::string field = desc ? sort.substr(1) : sort;
  std::vector<const Ref*> rows;
  for (const auto& r : c.refs)
    if (keep(r)) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(), [&](const Ref* a, const Ref* b) {
    const auto ka = a->key(field), kb = b->key(field);
    if (ka.has_value() != kb.has_value()) return ka.has_value();
    if (ka && *ka != *kb) return desc ? *kb < *ka : *ka < *kb;
    return desc ? b->id < a->id : a->id < b->id;
  });
  std::vector<std::string> ids;
  for (const Ref* r : rows) ids.push_back(r->id);
  return ids;
}

// Walks every page of `q` and compares the concatenation with the reference.
void check_pages(const Store& store, const Corpus& c, RunQuery q, const Pred& keep) {
  SCOPED_TRACE("sort=" + q.sort + " limit=" + std::to_string(q.limit));
  const auto expected = reference(c, keep, q.sort);
  std::vector<std::string> got;
  std::set<std::string> seen;
  std::size_t pages = 0;
  for (;;) {
    const RunPage page = store.list_runs(q);
    ++pages;
    ASSERT_EQ(page.total, static_cast<std::int64_t>(expected.size())) << "page " << pages;
    ASSERT_LE(page.items.size(), q.limit);
    for (const auto& item : page.items) {
      EXPECT_TRUE(seen.insert(item.id).second) << "duplicate " << item.id;
      got.push_back(item.id);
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

bool in_range(const std::optional<double>& v, std::optional<double> lo, std::optional<double> hi) {
  return v && (!lo || *v >= *lo) && (!hi || *v <= *hi);
}

TEST_P(StoreContract, WhitelistsAreTheDocumentedFields) {
  EXPECT_EQ(sortable_fields(), kSortFields);
  EXPECT_EQ(range_fields(), kRangeFields);
}

TEST_P(StoreContract, EverySortBothDirectionsPagedWithTheCursor) {
  const Corpus c = seed(*store, 150, 20240501);
  // Every field has NULLs and non-NULLs in the data (else the NULL ordering is not tested).
  for (const auto& f : kSortFields) {
    int nulls = 0;
    for (const auto& r : c.refs) nulls += !r.key(f);
    if (f != "id" && f != "created_at") {
      EXPECT_GT(nulls, 0) << f;
      EXPECT_LT(nulls, 150) << f;
    }
  }
  for (const auto& f : kSortFields) {
    for (const char* dir : {"", "-"}) {
      RunQuery q;
      q.sort = std::string(dir) + f;
      q.limit = 17;  // 9 pages
      check_pages(*store, c, q, [](const Ref&) { return true; });
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  // With a filter, one long page, and a chain of single-run pages.
  RunQuery snakes;
  snakes.robot = "snake";
  snakes.sort = "-links";
  snakes.limit = 500;
  check_pages(*store, c, snakes, [](const Ref& r) { return r.robot == "snake"; });
  RunQuery one;
  one.status = "completed";
  one.sort = "cot";
  one.limit = 1;
  check_pages(*store, c, one, [](const Ref& r) { return r.status == "completed"; });
  RunQuery dflt;  // the default sort: -created_at
  dflt.limit = 40;
  EXPECT_EQ(dflt.sort, "-created_at");
  check_pages(*store, c, dflt, [](const Ref&) { return true; });
}

TEST_P(StoreContract, EveryFilterMatchesAReferenceFilter) {
  const Corpus c = seed(*store, 180, 77);
  const std::string sweep_a = c.sweep_a;
  auto check = [&](RunQuery q, const Pred& keep, const std::string& what) {
    SCOPED_TRACE(what);
    q.limit = 23;
    const auto expected = reference(c, keep, q.sort);
    EXPECT_GT(expected.size(), 0u) << "the filter matches nothing in the data: a weak case";
    check_pages(*store, c, q, keep);
  };
  RunQuery q;
  q.robot = "rov";
  check(
      q, [](const Ref& r) { return r.robot == "rov"; }, "robot=rov");
  for (const char* st : {"queued", "running", "completed", "time_limit", "diverged", "failed"}) {
    RunQuery s;
    s.status = st;
    s.sort = "id";
    check(
        s, [&](const Ref& r) { return r.status == st; }, std::string("status=") + st);
  }
  RunQuery links;
  links.links = 5;
  check(
      links, [](const Ref& r) { return r.links == 5; }, "links=5");
  RunQuery pattern;
  pattern.pattern = "eel";
  pattern.sort = "-alpha_deg";
  check(
      pattern, [](const Ref& r) { return r.pattern == "eel"; }, "pattern=eel");
  RunQuery method;
  method.solver_method = "adams";
  method.robot = "snake";
  check(
      method, [](const Ref& r) { return r.solver_method == "adams" && r.robot == "snake"; }, "solver_method+robot");
  RunQuery sweep;
  sweep.sweep_id = sweep_a;
  sweep.sort = "-energy_j";
  check(
      sweep, [&](const Ref& r) { return r.sweep_id == sweep_a; }, "sweep_id");
  RunQuery tag;
  tag.tag = "fig3";
  check(
      tag, [](const Ref& r) { return has_tag(r, "fig3"); }, "tag=fig3");
  RunQuery tag_case;  // exact: "baseline" is not "Baseline"
  tag_case.tag = "baseline";
  EXPECT_EQ(store->list_runs(tag_case).total, 0);
  tag_case.tag = "Baseline";
  check(
      tag_case, [](const Ref& r) { return has_tag(r, "Baseline"); }, "tag=Baseline");
  RunQuery tag_prefix;  // exact: "fig" is no tag
  tag_prefix.tag = "fig";
  EXPECT_EQ(store->list_runs(tag_prefix).total, 0);

  // Free text: case-insensitive substrings of the note or of a tag; % and _ are literal.
  for (const std::string needle : {"keyword3", "KEYWORD3", "baseline", "eel-st", "50", "50%_", "%", "_", "run 1"}) {
    RunQuery t;
    t.text = needle;
    t.sort = "id";
    check(
        t, [&](const Ref& r) { return has_text(r, needle); }, "q=" + needle);
  }
  RunQuery none_text;
  none_text.text = "no such words anywhere";
  EXPECT_EQ(store->list_runs(none_text).total, 0);

  // Ranges: inclusive bounds (a bound equal to a stored value keeps that run), NULL never matches.
  for (const auto& f : kRangeFields) {
    std::vector<double> values;
    for (const auto& r : c.refs)
      if (auto v = r.number(f)) values.push_back(*v);
    std::sort(values.begin(), values.end());
    ASSERT_FALSE(values.empty()) << f;
    const double lo = values[values.size() / 4], hi = values[(3 * values.size()) / 4];
    RunQuery both;
    both.ranges = {RangeFilter{f, lo, hi}};
    both.sort = f;
    check(
        both, [&](const Ref& r) { return in_range(r.number(f), lo, hi); }, f + " in [lo, hi]");
    RunQuery min_only;
    min_only.ranges = {RangeFilter{f, hi, std::nullopt}};
    check(
        min_only, [&](const Ref& r) { return in_range(r.number(f), hi, std::nullopt); }, f + "_min");
    RunQuery max_only;
    max_only.ranges = {RangeFilter{f, std::nullopt, lo}};
    max_only.sort = "-" + f;
    check(
        max_only, [&](const Ref& r) { return in_range(r.number(f), std::nullopt, lo); }, f + "_max");
  }
  RunQuery two_ranges;
  two_ranges.ranges = {{"cot", std::nullopt, 0.5}, {"energy_j", 2000.0, std::nullopt}};
  check(
      two_ranges,
      [](const Ref& r) {
        return in_range(r.num.at("cot"), std::nullopt, 0.5) && in_range(r.num.at("energy_j"), 2000, std::nullopt);
      },
      "cot_max + energy_j_min");

  // The creation window: both bounds strict. A bound equal to a run's created_at excludes it.
  const std::string lo = c.refs[30].created_at, hi = c.refs[120].created_at;
  RunQuery window;
  window.created_after = lo;
  window.created_before = hi;
  window.sort = "created_at";
  check(
      window, [&](const Ref& r) { return r.created_at > lo && r.created_at < hi; }, "created window");
  RunQuery after;
  after.created_after = "2024-01-01T01:00:00+01:00";  // = 2024-01-01T00:00:00Z: excludes nothing after it
  check(
      after, [&](const Ref& r) { return r.created_at > "2024-01-01T00:00:00.000Z"; }, "created_after with a zone");
  RunQuery before;
  before.created_before = "2024-01-01";
  EXPECT_EQ(store->list_runs(before).total, 0);  // every run is created at or after 2024-01-01T00:00Z
  RunQuery day;
  day.created_before = "2024-01-02";
  check(
      day, [&](const Ref& r) { return r.created_at < "2024-01-02T00:00:00.000Z"; }, "created_before a date");

  // Combined: everything at once.
  RunQuery all;
  all.robot = "snake";
  all.status = "completed";
  all.text = "a";
  all.ranges = {{"time_s", 5.0, 15.0}};
  all.sort = "-mean_speed_m_s";
  check(
      all,
      [](const Ref& r) {
        return r.robot == "snake" && r.status == "completed" && has_text(r, "a") && in_range(r.num.at("time_s"), 5, 15);
      },
      "combined");

  // No match: an empty page without a cursor.
  RunQuery none;
  none.links = 999;
  const auto empty = store->list_runs(none);
  EXPECT_EQ(empty.total, 0);
  EXPECT_TRUE(empty.items.empty());
  EXPECT_FALSE(empty.next_cursor);
}

TEST_P(StoreContract, ListedItemsCarryTheirSummaryAndDocumentsOnlyWhenAsked) {
  const Corpus c = seed(*store, 60, 5);
  std::map<std::string, const Ref*> by_id;
  for (const auto& r : c.refs) by_id[r.id] = &r;
  for (const bool docs : {false, true}) {
    RunQuery q;
    q.sort = "id";
    q.limit = 500;
    q.include_documents = docs;
    const auto page = store->list_runs(q);
    ASSERT_EQ(page.items.size(), c.refs.size());
    for (const auto& item : page.items) {
      const Ref& r = *by_id.at(item.id);
      EXPECT_EQ(item.robot, r.robot);
      EXPECT_EQ(to_string(item.status), r.status);
      EXPECT_EQ(item.created_at, r.created_at);
      EXPECT_EQ(item.started_at, r.started_at);
      EXPECT_EQ(item.finished_at, r.finished_at);
      EXPECT_EQ(item.sweep_id, r.sweep_id);
      EXPECT_EQ(item.tags, r.tags);
      EXPECT_EQ(item.note, r.note);
      EXPECT_EQ(item.summary.links, r.links);
      EXPECT_EQ(item.summary.pattern, r.pattern);
      EXPECT_EQ(item.summary.solver_method, r.solver_method);
      for (const auto& f : kRangeFields) {
        if (f == "links") continue;
        const std::map<std::string, std::optional<double>> got = {
            {"alpha_deg", item.summary.alpha_deg},
            {"omega_deg_s", item.summary.omega_deg_s},
            {"delta_deg", item.summary.delta_deg},
            {"gamma_deg", item.summary.gamma_deg},
            {"tau_x_n", item.summary.tau_x_n},
            {"rtol", item.summary.rtol},
            {"distance_m", item.summary.distance_m},
            {"time_s", item.summary.time_s},
            {"energy_j", item.summary.energy_j},
            {"cot", item.summary.cot},
            {"mean_power_w", item.summary.mean_power_w},
            {"mean_speed_m_s", item.summary.mean_speed_m_s},
            {"energy_balance_residual", item.summary.energy_balance_residual}};
        EXPECT_EQ(got.at(f), r.num.at(f)) << item.id << " " << f;
      }
      EXPECT_EQ(item.request_json.empty(), !docs);
      EXPECT_EQ(item.normalized_request_json.empty(), !docs);
      if (!docs) EXPECT_FALSE(item.result_json);
      else EXPECT_EQ(item.result_json.has_value(), r.num.at("distance_m").has_value());
    }
  }
}

TEST_P(StoreContract, QueryErrorsCarryFieldValueAndLimit) {
  for (int i = 0; i < 4; ++i) {
    const auto r = make(snake_request(3 + i));
    finish(r.id, result_of(4, 7, 20, 0.1 * i));
  }
  auto error = [&](RunQuery q) { return error_of<QueryError>([&] { return store->list_runs(q); }); };
  RunQuery q;
  q.sort = "-energy; DROP TABLE runs";
  auto e = error(q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "sort");
  EXPECT_EQ(e->value(), "-energy; DROP TABLE runs");
  EXPECT_NE(e->limit().find("cot"), std::string::npos) << e->limit();
  for (const std::string bad : {"message", "note", "--cot", "cot-", "", "-"}) {
    q.sort = bad;
    EXPECT_TRUE(error(q)) << "sort=" << bad;
  }
  q = {};
  q.limit = 501;
  e = error(q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "limit");
  EXPECT_EQ(e->value(), "501");
  EXPECT_NE(e->limit().find("500"), std::string::npos);
  q.limit = 0;
  EXPECT_TRUE(error(q));
  q.limit = 500;
  EXPECT_FALSE(error(q));

  // Cursors: not base64url, base64url of something else, of another sort or direction.
  q = {};
  q.cursor = "!!not-base64!!";
  EXPECT_EQ(error(q).value().field(), "cursor");
  q.cursor = "eyJhIjoxfQ";  // {"a":1}
  EXPECT_EQ(error(q).value().field(), "cursor");
  RunQuery by_cot;
  by_cot.sort = "cot";
  by_cot.limit = 1;
  const auto page = store->list_runs(by_cot);
  ASSERT_TRUE(page.next_cursor);
  for (const std::string other : {"-created_at", "-cot", "energy_j", "id"}) {
    q = {};
    q.sort = other;
    q.cursor = page.next_cursor;
    e = error(q);
    ASSERT_TRUE(e) << other;
    EXPECT_EQ(e->field(), "cursor");
    EXPECT_NE(e->limit().find("sort=cot"), std::string::npos) << e->limit();
  }
  q = by_cot;
  q.cursor = page.next_cursor->substr(0, page.next_cursor->size() / 2);  // cut: no longer a cursor
  EXPECT_TRUE(error(q));

  q = {};
  q.ranges = {RangeFilter{"note", 1.0, std::nullopt}};
  EXPECT_EQ(error(q).value().field(), "range");
  q.ranges = {RangeFilter{"cot", 2.0, 1.0}};
  EXPECT_EQ(error(q).value().field(), "cot_min");
  q.ranges = {RangeFilter{"cot", std::numeric_limits<double>::quiet_NaN(), std::nullopt}};
  EXPECT_EQ(error(q).value().field(), "cot_min");
  q.ranges = {RangeFilter{"cot", std::nullopt, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(error(q).value().field(), "cot_max");
  q = {};
  q.created_after = "yesterday";
  EXPECT_EQ(error(q).value().field(), "created_after");
  q = {};
  q.created_before = "2024-03-01T00:00:00";  // no zone
  EXPECT_EQ(error(q).value().field(), "created_before");
  q = {};
  q.status = "done";
  EXPECT_EQ(error(q).value().field(), "status");
  q = {};
  q.robot = std::string(65, 'r');  // longer than any robot name the store keeps
  EXPECT_EQ(error(q).value().field(), "robot");
  q = {};
  q.text = "line\nbreak";
  EXPECT_EQ(error(q).value().field(), "q");
  EXPECT_EQ(store->list_runs({}).total, 4);  // and nothing was dropped
}

TEST_P(StoreContract, SeveralThreadsWriteAndReadAtOnce) {
  constexpr int kWriters = 3, kPerWriter = 40, kReaders = 2;
  std::atomic<int> writers_left{kWriters};
  std::vector<std::string> failures(kWriters + kReaders);
  std::vector<std::vector<std::string>> ids(kWriters);
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      try {
        for (int i = 0; i < kPerWriter; ++i) {
          const auto r = store->create_run(new_run(snake_request(2 + i % 10), {numbered("w", w), "c"}));
          ids[static_cast<std::size_t>(w)].push_back(r.id);
          store->mark_running(r.id).get();
          store->update_progress(r.id, RunProgress{1, 0.5, 2, 0.5});
          FinishRun fin;
          fin.result_json = result_of(4, 1 + i, 10 + i, 0.01 * (i % 50));
          if (i % 4 == 0) fin.samples = SampleTable{{"t_s", "x_m"}, {0, 0, 0.5, 1.0 * i}};
          store->finish_run(r.id, fin).get();
          if (i % 10 == 9) {
            RunPatch p;
            p.note = "patched by " + std::to_string(w);
            store->patch_run(r.id, p);
          }
        }
      } catch (const std::exception& e) {
        failures[static_cast<std::size_t>(w)] = e.what();
      }
      --writers_left;
    });
  }
  for (int t = 0; t < kReaders; ++t) {
    threads.emplace_back([&, t] {
      try {
        std::int64_t last_total = 0;
        for (int iter = 0; iter < 3000 && (writers_left > 0 || iter == 0); ++iter) {
          RunQuery q;
          q.sort = t == 0 ? "-created_at" : "cot";
          q.limit = 20;
          q.tag = "c";
          const auto page = store->list_runs(q);
          if (page.total < last_total) failures[kWriters + t] = "total went down";
          last_total = page.total;
          for (const auto& item : page.items)
            if (item.status == RunState::completed && !item.summary.cot)
              failures[kWriters + t] = "completed without cot";
          if (!page.items.empty()) {
            const auto one = store->get_run(page.items.front().id);
            if (!one || one->normalized_request_json.empty()) failures[kWriters + t] = "listed run not readable";
          }
        }
      } catch (const std::exception& e) {
        failures[kWriters + t] = e.what();
      }
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& f : failures) EXPECT_EQ(f, "");
  std::set<std::string> all;
  for (const auto& v : ids) all.insert(v.begin(), v.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kWriters * kPerWriter));
  RunQuery done;
  done.status = "completed";
  EXPECT_EQ(store->list_runs(done).total, kWriters * kPerWriter);
  for (int w = 0; w < kWriters; ++w) {
    RunQuery mine;
    mine.tag = numbered("w", w);
    EXPECT_EQ(store->list_runs(mine).total, kPerWriter);
    RunQuery patched;
    patched.text = "patched by " + std::to_string(w);
    EXPECT_EQ(store->list_runs(patched).total, kPerWriter / 10);
  }
  const auto s = store->get_samples(ids[1][8]);  // writer 1, i = 8: samples {0, 0, 0.5, 8}
  ASSERT_TRUE(s);
  EXPECT_EQ(s->values, (std::vector<double>{0, 0, 0.5, 8.0}));
}

// Issue 12 on PostgreSQL: a database of schema version 2 (robot limited to snake and rov by
// runs_robot_check, as version 2 made it) opened by this eelab keeps its runs, is at the latest
// version (4: step 3 drops the list, step 4 adds the store events' triggers), and stores a robot
// of another name. The version-2 database is made here: a store's tables put back with psql to
// version 2's constraint, without step 4's triggers, and version number 2.
// (SQLite: tests/db/schema_test.cpp.)
TEST(PostgresSchema, Version2DatabaseLosesTheRobotListKeepingItsRuns) {
  const char* base = std::getenv("EELAB_TEST_PG_URL");
  if (!base || !*base) GTEST_SKIP() << "EELAB_TEST_PG_URL is not set (scripts/test-postgres.sh sets it)";
  const std::string db = "eelab_test_" + std::to_string(getpid()) + "_v2";
  ASSERT_EQ(run_psql(base, "DROP DATABASE IF EXISTS " + db + " WITH (FORCE)").first, 0);
  ASSERT_EQ(run_psql(base, "CREATE DATABASE " + db).first, 0);
  const std::string url = with_database(base, db);
  auto expect_version = [&](int v) {
    const auto [rc, out] =
        run_psql(url, "DO $$ BEGIN IF (SELECT version FROM eelab_schema) <> " + std::to_string(v) +
                          " THEN RAISE EXCEPTION 'schema version is not " + std::to_string(v) + "'; END IF; END $$");
    EXPECT_EQ(rc, 0) << out;
  };
  std::string snake_id;
  {
    auto store = open_store(url);
    snake_id = store->create_run(new_run(snake_request(7))).id;
  }
  const auto [rc, out] =
      run_psql(url,
               "BEGIN; DROP TRIGGER runs_notify_insert ON runs; DROP TRIGGER runs_notify_status ON runs; "
               "DROP TRIGGER sweeps_notify ON sweeps; DROP FUNCTION eelab_notify_run(); "
               "DROP FUNCTION eelab_notify_sweep(); ALTER TABLE runs DROP CONSTRAINT runs_robot_name; "
               "ALTER TABLE runs ADD CONSTRAINT runs_robot_check CHECK (robot IN ('snake','rov')); "
               "UPDATE eelab_schema SET version = 2; COMMIT;");
  ASSERT_EQ(rc, 0) << out;
  expect_version(2);
  EXPECT_NE(run_psql(url, "UPDATE runs SET robot = 'eel'").first, 0) << "the version-2 CHECK did not refuse 'eel'";
  {
    auto store = open_store(url);
    expect_version(4);
    ASSERT_TRUE(store->get_run(snake_id));
    EXPECT_EQ(store->get_run(snake_id)->robot, "snake");
    EXPECT_EQ(store->get_run(snake_id)->summary.links, 7);
    const auto eel = store->create_run(new_run(json{{"robot", "eel"}}));
    EXPECT_EQ(store->get_run(eel.id)->robot, "eel");
    EXPECT_EQ(store->list_runs({}).total, 2);
    std::vector<std::string> problems;
    EXPECT_TRUE(store->integrity_check(&problems)) << (problems.empty() ? "" : problems.front());
  }
  EXPECT_NE(run_psql(url, "UPDATE runs SET robot = ''").first, 0) << "the version-3 CHECK did not refuse ''";
  EXPECT_EQ(run_psql(base, "DROP DATABASE IF EXISTS " + db + " WITH (FORCE)").first, 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::Values(Backend::sqlite, Backend::postgresql),
                         backend_name);

}  // namespace
}  // namespace eelab::db::test
