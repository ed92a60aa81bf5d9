#include "db/postgres_store.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <pqxx/pqxx>
#include <random>
#include <thread>
#include <unordered_map>

#include "db/internal/codec.hpp"
#include "db/internal/postgres_schema.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/validation.hpp"
#include "db/open_store.hpp"
#include "db/summary.hpp"

namespace eelab::db {

namespace {

using nlohmann::json;
using detail::check_samples;
using detail::check_text;
using detail::checked_tags;
using detail::parse_document;

constexpr const char* kRunColumns =
    "r.id, r.robot, r.status, r.created_at, r.started_at, r.finished_at, r.version, r.request_hash, "
    "r.idempotency_key, r.sweep_id, r.tags, r.note, r.message, "
    "r.links, r.pattern, r.alpha_deg, r.omega_deg_s, r.delta_deg, r.gamma_deg, r.tau_x_n, r.solver_method, r.rtol, "
    "r.distance_m, r.time_s, r.energy_j, r.cot, r.mean_power_w, r.mean_speed_m_s, r.energy_balance_residual, "
    "(SELECT s.row_count FROM samples s WHERE s.run_id = r.id)";
constexpr int kDocColumn = 30;
constexpr const char* kDocColumns = ", d.request, d.normalized_request, d.result";
constexpr const char* kDocJoin = " LEFT JOIN run_documents d ON d.run_id = r.id";
constexpr const char* kSweepColumns = "id, created_at, updated_at, status, spec, total, done, failed, message";

// Statement parameters as text (NULL as nullopt): PostgreSQL infers each one's type from the
// column it meets; doubles are written with 17 significant digits, so they round-trip exactly.
class Params {
 public:
  Params& add(std::optional<std::string> v) {
    values_.push_back(std::move(v));
    return *this;
  }
  Params& add(const std::string& v) { return add(std::optional<std::string>(v)); }
  Params& add(const char* v) { return add(std::optional<std::string>(v)); }
  Params& add(std::int64_t v) { return add(std::to_string(v)); }
  Params& add(const std::optional<std::int64_t>& v) { return v ? add(*v) : add(std::optional<std::string>()); }
  Params& add(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return add(std::string(buf));
  }
  Params& add(const std::optional<double>& v) { return v ? add(*v) : add(std::optional<std::string>()); }
  Params& add(const sql::Value& v) {
    switch (v.index()) {
      case 1: return add(std::get<std::int64_t>(v));
      case 2: return add(std::get<double>(v));
      case 3: return add(std::get<std::string>(v));
      default: return add(std::optional<std::string>());
    }
  }
  pqxx::result exec(pqxx::transaction_base& tx, const std::string& sql) const {
    std::vector<const char*> ptrs;
    ptrs.reserve(values_.size());
    for (const auto& v : values_) ptrs.push_back(v ? v->c_str() : nullptr);
    return tx.exec_params(sql, pqxx::prepare::make_dynamic_params(ptrs));
  }

 private:
  std::vector<std::optional<std::string>> values_;
};

// The query plan's "?" placeholders as $1, $2, ... (outside quoted literals).
std::string numbered(const std::string& sql) {
  std::string out;
  int n = 0;
  bool quoted = false;
  for (char c : sql) {
    if (c == '\'') quoted = !quoted;
    if (c == '?' && !quoted) {
      out += '$';
      out += std::to_string(++n);
    } else {
      out += c;
    }
  }
  return out;
}

std::optional<std::string> opt_text(const pqxx::field& f) {
  return f.is_null() ? std::nullopt : std::optional<std::string>(f.c_str());
}
std::optional<double> opt_real(const pqxx::field& f) {
  return f.is_null() ? std::nullopt : std::optional<double>(f.as<double>());
}
std::optional<std::int64_t> opt_int(const pqxx::field& f) {
  return f.is_null() ? std::nullopt : std::optional<std::int64_t>(f.as<std::int64_t>());
}

RunRecord read_run(const pqxx::row& s, bool docs) {
  RunRecord r;
  r.id = s[0].c_str();
  r.robot = s[1].c_str();
  r.status = parse_run_state(s[2].c_str()).value_or(RunState::failed);
  r.created_at = s[3].c_str();
  r.started_at = opt_text(s[4]);
  r.finished_at = opt_text(s[5]);
  r.version = s[6].c_str();
  r.request_hash = s[7].c_str();
  r.idempotency_key = opt_text(s[8]);
  r.sweep_id = opt_text(s[9]);
  r.tags = detail::parse_tags(s[10].c_str());
  r.note = s[11].c_str();
  r.message = s[12].c_str();
  auto& m = r.summary;
  m.links = opt_int(s[13]);
  m.pattern = opt_text(s[14]);
  m.alpha_deg = opt_real(s[15]);
  m.omega_deg_s = opt_real(s[16]);
  m.delta_deg = opt_real(s[17]);
  m.gamma_deg = opt_real(s[18]);
  m.tau_x_n = opt_real(s[19]);
  m.solver_method = opt_text(s[20]);
  m.rtol = opt_real(s[21]);
  m.distance_m = opt_real(s[22]);
  m.time_s = opt_real(s[23]);
  m.energy_j = opt_real(s[24]);
  m.cot = opt_real(s[25]);
  m.mean_power_w = opt_real(s[26]);
  m.mean_speed_m_s = opt_real(s[27]);
  m.energy_balance_residual = opt_real(s[28]);
  r.sample_rows = opt_int(s[29]).value_or(0);
  if (docs) {
    r.request_json = s[kDocColumn].c_str();
    r.normalized_request_json = s[kDocColumn + 1].c_str();
    r.result_json = opt_text(s[kDocColumn + 2]);
  }
  return r;
}

SweepRecord read_sweep(const pqxx::row& s) {
  SweepRecord r;
  r.id = s[0].c_str();
  r.created_at = s[1].c_str();
  r.updated_at = s[2].c_str();
  r.status = parse_sweep_state(s[3].c_str()).value_or(SweepState::failed);
  r.spec_json = s[4].c_str();
  r.total = s[5].as<std::int64_t>();
  r.done = s[6].as<std::int64_t>();
  r.failed = s[7].as<std::int64_t>();
  r.message = s[8].c_str();
  return r;
}

// PostgreSQL text cannot hold NUL characters; SQLite's can. Refused here as bad input.
void check_no_nul(const std::string& field, const std::string& value) {
  if (value.find('\0') != std::string::npos) throw ValidationError(field, "", "no NUL characters (U+0000)");
}

// A libpqxx exception as the store's error (db/errors.hpp); rethrows the store's own.
[[noreturn]] void rethrow_as_store_error() {
  try {
    throw;
  } catch (const StoreError&) {
    throw;
  } catch (const pqxx::broken_connection& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "the database server cannot be reached", true);
  } catch (const pqxx::sql_error& e) {
    const std::string state = e.sqlstate();
    const std::string what = "PostgreSQL error " + state + ": " + e.what();
    if (state == "40001" || state == "40P01" || state == "55P03" || state == "57014")
      throw DatabaseError(what, "the write conflicted with another transaction or waited too long", true);
    if (state == "53100") throw DatabaseError(what, "the disk or the store's size limit is full", false);
    if (state == "25006") throw DatabaseError(what, "the database is read-only", false);
    if (state == "54000" || state == "54001") throw DatabaseError(what, "a value is larger than the store's limit", false);
    if (state.rfind("08", 0) == 0 || state.rfind("57P", 0) == 0 || state == "53300")
      throw DatabaseError(what, "the database server cannot be reached or refuses connections", true);
    if (state.rfind("23", 0) == 0) throw DatabaseError(what, "the write conflicts with the stored data", false);
    throw DatabaseError(what, "a database error", false);
  } catch (const pqxx::in_doubt_error& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "the connection was lost during a commit", true);
  } catch (const pqxx::failure& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "a database error", false);
  }
}

template <class T>
std::future<T> ready(T value) {
  std::promise<T> p;
  p.set_value(std::move(value));
  return p.get_future();
}
std::future<void> ready_void() {
  std::promise<void> p;
  p.set_value();
  return p.get_future();
}
template <class T, class F>
std::future<T> as_future(F fn) {
  std::promise<T> p;
  try {
    if constexpr (std::is_void_v<T>) {
      fn();
      p.set_value();
    } else {
      p.set_value(fn());
    }
  } catch (...) {
    p.set_exception(std::current_exception());
  }
  return p.get_future();
}

struct Unrecorded {
  std::string finished_at, message;
};
struct UnrecordedSweep {
  std::string status, updated_at;
  std::optional<std::string> message;
};

}  // namespace

// -----------------------------------------------------------------------------------------------
struct PostgresStore::Impl {
  std::string url;
  PostgresOptions options;
  int schema_version = 0;
  detail::IdGenerator ids;
  std::int64_t owner_key = 0;
  std::unique_ptr<pqxx::connection> owner_conn;  // holds pg_advisory_lock(owner_key)

  std::mutex pool_mutex;
  std::condition_variable pool_ready;
  std::vector<std::unique_ptr<pqxx::connection>> idle;
  std::size_t open_connections = 0;

  std::mutex progress_mutex;
  std::unordered_map<std::string, RunProgress> progress;

  std::mutex unrecorded_mutex;
  std::condition_variable retry_wake;
  std::map<std::string, Unrecorded> unrecorded;
  std::map<std::string, UnrecordedSweep> unrecorded_sweeps;
  bool stopping = false;
  std::thread retry_thread;

  ~Impl() {
    {
      std::lock_guard lock(unrecorded_mutex);
      stopping = true;
    }
    retry_wake.notify_all();
    if (retry_thread.joinable()) retry_thread.join();
  }

  // --- connections --------------------------------------------------------------------------
  class Lease {
   public:
    Lease(Impl& impl, std::unique_ptr<pqxx::connection> c) : impl_(impl), c_(std::move(c)) {}
    ~Lease() { impl_.give_back(std::move(c_)); }
    pqxx::connection& operator*() { return *c_; }
    void drop() { c_.reset(); }  // broken: not back into the pool

   private:
    Impl& impl_;
    std::unique_ptr<pqxx::connection> c_;
  };

  Lease acquire() {
    std::unique_lock lock(pool_mutex);
    if (!pool_ready.wait_for(lock, options.acquire_timeout,
                             [&] { return !idle.empty() || open_connections < options.max_connections; }))
      throw DatabaseError("PostgreSQL: no pooled connection free within the acquire timeout",
                          "every connection to the database is busy", true);
    if (!idle.empty()) {
      auto c = std::move(idle.back());
      idle.pop_back();
      return Lease(*this, std::move(c));
    }
    ++open_connections;
    lock.unlock();
    try {
      return Lease(*this, std::make_unique<pqxx::connection>(url));
    } catch (...) {
      {
        std::lock_guard relock(pool_mutex);
        --open_connections;
      }
      pool_ready.notify_one();
      rethrow_as_store_error();
    }
  }

  void give_back(std::unique_ptr<pqxx::connection> c) {
    {
      std::lock_guard lock(pool_mutex);
      if (c && c->is_open()) idle.push_back(std::move(c));
      else --open_connections;
    }
    pool_ready.notify_one();
  }

  // Runs fn(tx) in one transaction on a pooled connection and commits; errors as db/errors.hpp.
  template <class F>
  auto transact(F fn) -> decltype(fn(std::declval<pqxx::work&>())) {
    Lease c = acquire();
    try {
      pqxx::work tx(*c);
      if constexpr (std::is_void_v<decltype(fn(tx))>) {
        fn(tx);
        tx.commit();
      } else {
        auto out = fn(tx);
        tx.commit();
        return out;
      }
    } catch (const pqxx::broken_connection&) {
      c.drop();
      rethrow_as_store_error();
    } catch (...) {
      rethrow_as_store_error();
    }
  }
  template <class F>
  auto read(F fn) {
    return transact(std::move(fn));  // a read-only use of the same path: one snapshot per call
  }

  // --- memory-only state --------------------------------------------------------------------
  void attach(RunRecord& r) {
    {
      std::lock_guard lock(unrecorded_mutex);
      if (auto it = unrecorded.find(r.id); it != unrecorded.end() && !is_terminal(r.status)) {
        r.status = RunState::failed;
        r.finished_at = it->second.finished_at;
        r.message = it->second.message;
        r.result_json.reset();
        r.sample_rows = 0;
        return;
      }
    }
    if (r.status != RunState::running) return;
    std::lock_guard lock(progress_mutex);
    if (auto it = progress.find(r.id); it != progress.end()) r.progress = it->second;
  }
  void attach(SweepRecord& s) {
    std::lock_guard lock(unrecorded_mutex);
    if (auto it = unrecorded_sweeps.find(s.id);
        it != unrecorded_sweeps.end() && (s.status == SweepState::queued || s.status == SweepState::running)) {
      s.status = parse_sweep_state(it->second.status).value_or(SweepState::failed);
      s.updated_at = it->second.updated_at;
      if (it->second.message) s.message = *it->second.message;
    }
  }
  void drop_progress(const std::string& id) {
    std::lock_guard lock(progress_mutex);
    progress.erase(id);
  }

  // --- writes -------------------------------------------------------------------------------
  // A run recorded `failed` without result, summary or samples; no change once it has finished.
  // A point of a sweep on the shared queue that has ended: counted in its sweep in the
  // transaction that ends it (so exactly once); the sweep completes with its last point.
  static void count_in_sweep(pqxx::work& tx, const std::string& id, const std::string& status, const std::string& at) {
    Params().add(status).add(at).add(id).exec(
        tx, "UPDATE sweeps s SET done = s.done + 1, failed = s.failed + CASE WHEN $1 IN ('diverged', 'failed') "
            "THEN 1 ELSE 0 END, updated_at = $2, status = CASE WHEN s.done + 1 >= s.total THEN 'completed' "
            "ELSE 'running' END FROM runs r WHERE r.id = $3 AND r.runner = 'pool' AND s.id = r.sweep_id "
            "AND s.status IN ('queued', 'running')");
  }

  static void write_failure(pqxx::work& tx, const std::string& id, const std::string& finished_at,
                            const std::string& message) {
    const auto r = Params()
                       .add(finished_at)
                       .add(message)
                       .add(id)
                       .exec(tx,
                             "UPDATE runs SET status = 'failed', finished_at = $1, message = $2, distance_m = NULL, "
                             "time_s = NULL, energy_j = NULL, cot = NULL, mean_power_w = NULL, mean_speed_m_s = NULL, "
                             "energy_balance_residual = NULL WHERE id = $3 AND status IN ('queued', 'running') "
                             "RETURNING id");
    if (!r.empty()) count_in_sweep(tx, id, "failed", finished_at);
  }

  void keep_unrecorded(const std::string& id, Unrecorded u) {
    {
      std::lock_guard lock(unrecorded_mutex);
      unrecorded[id] = std::move(u);
    }
    retry_wake.notify_all();
  }

  // The retry thread: writes kept failures once the database takes them.
  void retry_loop() {
    std::unique_lock lock(unrecorded_mutex);
    while (!stopping) {
      retry_wake.wait_for(lock, options.retry_interval, [&] { return stopping; });
      if (stopping) return;
      if (unrecorded.empty() && unrecorded_sweeps.empty()) continue;
      auto runs = unrecorded;
      auto sweeps = unrecorded_sweeps;
      lock.unlock();
      std::vector<std::string> done_runs, done_sweeps;
      for (const auto& entry : runs) {  // (no structured bindings: clang 14 cannot capture them)
        const std::string& id = entry.first;
        const Unrecorded& u = entry.second;
        try {
          transact([&](pqxx::work& tx) { write_failure(tx, id, u.finished_at, u.message); });
          done_runs.push_back(id);
        } catch (const std::exception&) {  // not yet: the next round
        }
      }
      for (const auto& entry : sweeps) {
        const std::string& id = entry.first;
        const UnrecordedSweep& u = entry.second;
        try {
          transact([&](pqxx::work& tx) {
            Params().add(u.status).add(u.message).add(u.updated_at).add(id).exec(
                tx, "UPDATE sweeps SET status = $1, message = coalesce($2, message), updated_at = $3 "
                    "WHERE id = $4 AND status IN ('queued', 'running')");
          });
          done_sweeps.push_back(id);
        } catch (const std::exception&) {
        }
      }
      lock.lock();
      for (const auto& id : done_runs) unrecorded.erase(id);
      for (const auto& id : done_sweeps) unrecorded_sweeps.erase(id);
    }
  }

  RunRecord load(pqxx::work& tx, const std::string& id) {
    const auto rows = Params().add(id).exec(
        tx, std::string("SELECT ") + kRunColumns + kDocColumns + " FROM runs r" + kDocJoin + " WHERE r.id = $1");
    if (rows.empty()) throw NotFoundError("run", id);
    return read_run(rows[0], true);
  }

  [[noreturn]] static void refuse(pqxx::work& tx, const std::string& id, const char* wanted) {
    const auto rows = Params().add(id).exec(tx, "SELECT status FROM runs WHERE id = $1");
    if (rows.empty()) throw NotFoundError("run", id);
    throw ConflictError("run " + id + " is " + std::string(rows[0][0].c_str()) + ", not " + wanted);
  }
};

// -----------------------------------------------------------------------------------------------
PostgresStore::PostgresStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PostgresStore::~PostgresStore() = default;

int PostgresStore::latest_schema_version() { return detail::postgres_latest_schema_version(); }
int PostgresStore::schema_version() const { return impl_->schema_version; }
std::string PostgresStore::describe() const { return "PostgreSQL " + redacted_url(impl_->url); }

std::unique_ptr<PostgresStore> PostgresStore::open(const std::string& url, PostgresOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->url = url;
  impl->options = options;
  const std::string shown = redacted_url(url);
  try {
    impl->owner_conn = std::make_unique<pqxx::connection>(url);
  } catch (const std::exception& e) {
    throw OpenError(OpenError::Reason::connect, shown, std::string("cannot connect: ") + e.what());
  }
  try {
    impl->schema_version = detail::postgres_migrate(*impl->owner_conn);
  } catch (const OpenError&) {
    throw;
  } catch (const std::exception& e) {
    throw OpenError(OpenError::Reason::io, shown, std::string("cannot prepare the schema: ") + e.what());
  }
  // A random owner key, locked for as long as this store's first connection lives.
  std::random_device rd;
  std::mt19937_64 rng((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
  for (int attempt = 0; attempt < 8 && impl->owner_key == 0; ++attempt) {
    const auto key = static_cast<std::int64_t>(rng() >> 1);
    pqxx::nontransaction tx(*impl->owner_conn);
    if (tx.exec_params1("SELECT pg_try_advisory_lock($1)", key)[0].as<bool>()) impl->owner_key = key;
  }
  if (impl->owner_key == 0) throw OpenError(OpenError::Reason::io, shown, "cannot take an owner lock");
  Impl* raw = impl.get();
  impl->retry_thread = std::thread([raw] { raw->retry_loop(); });
  return std::unique_ptr<PostgresStore>(new PostgresStore(std::move(impl)));
}

// --- runs --------------------------------------------------------------------------------------
std::future<RunRecord> PostgresStore::submit_run(NewRun in) {
  check_text("request_hash", in.request_hash, 128, true);
  check_text("version", in.version, 128, true);
  check_text("note", in.note, 10'000, true);
  check_no_nul("note", in.note);
  if (in.idempotency_key) check_text("idempotency_key", *in.idempotency_key, 200, false);
  if (in.sweep_id) check_text("sweep_id", *in.sweep_id, 64, false);
  parse_document("request", in.request_json);
  const json normalized = parse_document("normalized_request", in.normalized_request_json);
  for (const auto* f : {&in.request_hash, &in.version, &in.request_json, &in.normalized_request_json})
    check_no_nul("request", *f);
  if (in.idempotency_key) check_no_nul("idempotency_key", *in.idempotency_key);

  RunRecord rec;
  rec.robot = robot_of_request(normalized);
  summarize_request(normalized, rec.summary);
  const Timestamp created = in.created_at.value_or(std::chrono::system_clock::now());
  rec.id = impl_->ids.next(created);
  rec.status = RunState::queued;
  rec.created_at = format_utc(created);
  rec.version = std::move(in.version);
  rec.request_hash = std::move(in.request_hash);
  rec.idempotency_key = std::move(in.idempotency_key);
  rec.sweep_id = std::move(in.sweep_id);
  rec.tags = checked_tags(in.tags);
  rec.note = std::move(in.note);
  rec.request_json = std::move(in.request_json);
  rec.normalized_request_json = std::move(in.normalized_request_json);
  const std::string tags_json = json(rec.tags).dump();
  const std::int64_t owner = impl_->owner_key;
  const bool for_workers = in.for_workers;

  return as_future<RunRecord>([&]() -> RunRecord {
    for (int attempt = 0;; ++attempt) {
      try {
        impl_->transact([&](pqxx::work& tx) {
          if (rec.sweep_id && Params().add(*rec.sweep_id).exec(tx, "SELECT 1 FROM sweeps WHERE id = $1").empty())
            throw NotFoundError("sweep", *rec.sweep_id);
          const auto& m = rec.summary;
          const auto inserted =
              Params()
                  .add(rec.id).add(rec.robot).add(rec.created_at).add(rec.version).add(rec.request_hash)
                  .add(rec.idempotency_key).add(rec.sweep_id).add(tags_json).add(rec.note)
                  .add(m.links).add(m.pattern).add(m.alpha_deg).add(m.omega_deg_s).add(m.delta_deg).add(m.gamma_deg)
                  .add(m.tau_x_n).add(m.solver_method).add(m.rtol).add(for_workers ? std::optional<std::int64_t>() : owner)
                  .add(for_workers ? "pool" : "server")
                  .exec(tx,
                        "INSERT INTO runs (id, robot, status, created_at, version, request_hash, idempotency_key, "
                        "sweep_id, tags, note, links, pattern, alpha_deg, omega_deg_s, delta_deg, gamma_deg, "
                        "tau_x_n, solver_method, rtol, owner_key, runner) VALUES ($1, $2, 'queued', $3, $4, $5, $6, "
                        "$7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, $18, $19, $20) "
                        "ON CONFLICT (idempotency_key) DO NOTHING RETURNING id");
          if (inserted.empty()) {  // the key is taken (by a committed run)
            const auto existing = Params().add(*rec.idempotency_key).exec(tx, "SELECT id FROM runs WHERE idempotency_key = $1");
            if (existing.empty()) throw DatabaseError("PostgreSQL: idempotency key race", "a concurrent write", true);
            throw IdempotencyConflict(impl_->load(tx, existing[0][0].c_str()));
          }
          Params().add(rec.id).add(rec.request_json).add(rec.normalized_request_json).exec(
              tx, "INSERT INTO run_documents (run_id, request, normalized_request) VALUES ($1, $2, $3)");
          for (const auto& t : rec.tags)
            Params().add(rec.id).add(t).exec(tx, "INSERT INTO run_tags (run_id, tag) VALUES ($1, $2)");
        });
        return rec;
      } catch (const DatabaseError& e) {
        if (!e.busy() || attempt >= 3) throw;  // a serialization retry, at most a few times
      }
    }
  });
}

std::future<void> PostgresStore::mark_running(const std::string& id, Timestamp started_at) {
  return as_future<void>([&] {
    impl_->transact([&](pqxx::work& tx) {
      const auto r = Params().add(format_utc(started_at)).add(id).exec(
          tx, "UPDATE runs SET status = 'running', started_at = $1 WHERE id = $2 AND status = 'queued' RETURNING id");
      if (r.empty()) Impl::refuse(tx, id, "queued");
    });
  });
}

std::future<void> PostgresStore::finish_run(const std::string& id, FinishRun f) {
  if (!is_terminal(f.status))
    throw ValidationError("status", to_string(f.status), "a terminal status (completed, time_limit, diverged, cancelled, failed)");
  check_text("message", f.message, 10'000, true);
  check_no_nul("message", f.message);
  RunSummary summary;
  std::optional<std::string> result;
  if (!f.result_json.empty()) {
    const json doc = parse_document("result", f.result_json);
    check_no_nul("result", f.result_json);
    summarize_result(doc, summary);
    if (f.message.empty())
      if (auto it = doc.find("message"); doc.is_object() && it != doc.end() && it->is_string()) f.message = it->get<std::string>();
    result = std::move(f.result_json);
  }
  std::optional<std::string> columns, data_hex;
  std::int64_t rows = 0;
  if (f.samples) {
    check_samples(*f.samples);
    rows = static_cast<std::int64_t>(f.samples->rows());
    columns = json(f.samples->columns).dump();
    const auto bytes = detail::pack_doubles(f.samples->values);
    static const char* hex = "0123456789abcdef";
    std::string h = "\\x";
    h.reserve(2 + 2 * bytes.size());
    for (unsigned char b : bytes) {
      h += hex[b >> 4];
      h += hex[b & 15];
    }
    data_hex = std::move(h);
  }
  const std::string status = to_string(f.status);
  const std::string finished_at = format_utc(f.finished_at.value_or(std::chrono::system_clock::now()));
  const std::string message = f.message;

  std::promise<void> done;
  try {
    impl_->transact([&](pqxx::work& tx) {
      const auto& m = summary;
      const auto r = Params()
                         .add(status).add(finished_at).add(message)
                         .add(m.distance_m).add(m.time_s).add(m.energy_j).add(m.cot).add(m.mean_power_w)
                         .add(m.mean_speed_m_s).add(m.energy_balance_residual).add(id).add(impl_->owner_key)
                         .exec(tx,
                               "UPDATE runs SET status = $1, finished_at = $2, message = $3, distance_m = $4, "
                               "time_s = $5, energy_j = $6, cot = $7, mean_power_w = $8, mean_speed_m_s = $9, "
                               "energy_balance_residual = $10 WHERE id = $11 AND status IN ('queued', 'running') "
                               "AND (runner = 'server' OR $1 = 'cancelled' OR owner_key = $12) RETURNING id");
      if (r.empty()) Impl::refuse(tx, id, "queued or running (and, on the shared queue, claimed by this process)");
      Params().add(result).add(id).exec(tx, "UPDATE run_documents SET result = $1 WHERE run_id = $2");
      Impl::count_in_sweep(tx, id, status, finished_at);
      if (columns)
        Params().add(id).add(columns).add(rows).add(data_hex).exec(
            tx, "INSERT INTO samples (run_id, columns, row_count, data) VALUES ($1, $2, $3, $4::bytea) "
                "ON CONFLICT (run_id) DO UPDATE SET columns = EXCLUDED.columns, row_count = EXCLUDED.row_count, "
                "data = EXCLUDED.data");
    });
    impl_->drop_progress(id);
    done.set_value();
    return done.get_future();
  } catch (const DatabaseError&) {
    // The record could not be written: the run is recorded failed in its place, or kept.
    const auto cause = std::current_exception();
    const std::string failed = unstored_result_message(status, cause);
    try {
      impl_->transact([&](pqxx::work& tx) { Impl::write_failure(tx, id, finished_at, failed); });
    } catch (...) {
      impl_->keep_unrecorded(id, Unrecorded{finished_at, failed});
    }
    impl_->drop_progress(id);
    done.set_exception(cause);
  } catch (...) {
    done.set_exception(std::current_exception());
  }
  return done.get_future();
}

void PostgresStore::update_progress(const std::string& id, const RunProgress& progress) {
  std::lock_guard lock(impl_->progress_mutex);
  impl_->progress[id] = progress;
}

std::optional<RunRecord> PostgresStore::get_run(const std::string& id) const {
  auto rec = impl_->read([&](pqxx::work& tx) -> std::optional<RunRecord> {
    const auto rows = Params().add(id).exec(
        tx, std::string("SELECT ") + kRunColumns + kDocColumns + " FROM runs r" + kDocJoin + " WHERE r.id = $1");
    if (rows.empty()) return std::nullopt;
    return read_run(rows[0], true);
  });
  if (rec) impl_->attach(*rec);
  return rec;
}

RunPage PostgresStore::list_runs(const RunQuery& query) const {
  const detail::ListPlan plan = detail::plan_list(query, detail::TextSearch::ilike);
  const std::string select = std::string("SELECT ") + kRunColumns + (query.include_documents ? kDocColumns : "") +
                             " FROM runs r" + (query.include_documents ? kDocJoin : "");
  const bool resume_in_null_phase = plan.cursor && plan.cursor->null_phase;
  std::vector<std::string> conditions = plan.conditions;
  std::vector<sql::Value> binds = plan.binds;
  if (plan.tag) {
    conditions.push_back("EXISTS (SELECT 1 FROM run_tags t WHERE t.tag = ? AND t.run_id = r.id)");
    binds.push_back(*plan.tag);
  }
  RunPage page;
  std::size_t value_rows = 0;
  impl_->read([&](pqxx::work& tx) {
    {
      Params p;
      for (const auto& v : binds) p.add(v);
      page.total = p.exec(tx, numbered("SELECT count(*) FROM runs r" + detail::where_clause(conditions)))[0][0].as<std::int64_t>();
    }
    const std::size_t want = plan.limit + 1;
    for (const auto& phase : detail::page_phases(plan, conditions, true)) {
      if (!phase.with_values && page.items.size() >= want) break;
      Params p;
      for (const auto& v : binds) p.add(v);
      for (const auto& v : phase.binds) p.add(v);
      p.add(static_cast<std::int64_t>(want - page.items.size()));
      for (const auto& row : p.exec(tx, numbered(select + phase.sql))) page.items.push_back(read_run(row, query.include_documents));
      if (phase.with_values) value_rows = page.items.size();
    }
  });
  if (page.items.size() > plan.limit) {
    page.items.resize(plan.limit);
    const std::size_t last = plan.limit - 1;
    page.next_cursor =
        detail::encode_cursor(detail::cursor_after(page.items[last], plan, resume_in_null_phase || last >= value_rows));
  }
  for (auto& item : page.items) impl_->attach(item);
  return page;
}

std::optional<SampleTable> PostgresStore::get_samples(const std::string& id) const {
  return impl_->read([&](pqxx::work& tx) -> std::optional<SampleTable> {
    const auto rows = Params().add(id).exec(tx, "SELECT columns, row_count, data FROM samples WHERE run_id = $1");
    if (rows.empty()) return std::nullopt;
    SampleTable t;
    const json cols = json::parse(rows[0][0].c_str(), nullptr, false);
    if (cols.is_array())
      for (const auto& c : cols) t.columns.push_back(c.get<std::string>());
    const pqxx::binarystring data(rows[0][2]);
    if (data.size() % 8 != 0 || (!t.columns.empty() && data.size() / 8 != rows[0][1].as<std::size_t>() * t.columns.size()))
      throw DatabaseError("PostgreSQL: samples of run " + id + " do not match their row count", "the stored data is damaged",
                          false);
    t.values = detail::unpack_doubles(data.data(), data.size());
    return t;
  });
}

RunRecord PostgresStore::patch_run(const std::string& id, const RunPatch& patch) {
  std::optional<std::vector<std::string>> tags;
  if (patch.tags) tags = checked_tags(*patch.tags);
  if (patch.note) {
    check_text("note", *patch.note, 10'000, true);
    check_no_nul("note", *patch.note);
  }
  RunRecord rec = impl_->transact([&](pqxx::work& tx) {
    if (Params().add(id).exec(tx, "SELECT 1 FROM runs WHERE id = $1 FOR UPDATE").empty()) throw NotFoundError("run", id);
    if (tags) {
      Params().add(json(*tags).dump()).add(id).exec(tx, "UPDATE runs SET tags = $1 WHERE id = $2");
      Params().add(id).exec(tx, "DELETE FROM run_tags WHERE run_id = $1");
      for (const auto& t : *tags) Params().add(id).add(t).exec(tx, "INSERT INTO run_tags (run_id, tag) VALUES ($1, $2)");
    }
    if (patch.note) Params().add(*patch.note).add(id).exec(tx, "UPDATE runs SET note = $1 WHERE id = $2");
    return impl_->load(tx, id);
  });
  impl_->attach(rec);
  return rec;
}

bool PostgresStore::delete_run(const std::string& id) {
  const bool deleted = impl_->transact([&](pqxx::work& tx) {
    return !Params().add(id).exec(tx, "DELETE FROM runs WHERE id = $1 RETURNING id").empty();
  });
  impl_->drop_progress(id);
  return deleted;
}

CancelledCounts PostgresStore::mark_unfinished_as_cancelled(Timestamp now) {
  // Only the runs and sweeps of owners that have ended: their advisory lock is free.
  const std::string at = format_utc(now);
  return impl_->transact([&](pqxx::work& tx) {
    CancelledCounts n;
    std::vector<std::int64_t> dead;
    for (const auto& row : tx.exec(
             "SELECT DISTINCT owner_key FROM (SELECT owner_key FROM runs WHERE status IN ('queued', 'running') AND runner = 'server' "
             "UNION SELECT owner_key FROM sweeps WHERE status IN ('queued', 'running')) o"))
      if (!row[0].is_null()) {
        const auto key = row[0].as<std::int64_t>();
        if (key == impl_->owner_key) continue;
        if (tx.exec_params1("SELECT pg_try_advisory_xact_lock($1)", key)[0].as<bool>()) dead.push_back(key);
      }
    for (const auto key : dead) {
      n.runs += static_cast<std::int64_t>(
          Params().add(at).add("cancelled: the server stopped before the run finished").add(key).exec(
              tx, "UPDATE runs SET status = 'cancelled', finished_at = $1, "
                  "message = CASE WHEN message = '' THEN $2 ELSE message END "
                  "WHERE status IN ('queued', 'running') AND runner = 'server' AND owner_key = $3 RETURNING id").size());
      n.sweeps += static_cast<std::int64_t>(
          Params().add(at).add("cancelled: the server stopped before the sweep finished; POST .../resume runs the rest")
              .add(key)
              .exec(tx, "UPDATE sweeps SET status = 'cancelled', updated_at = $1, message = $2 "
                        "WHERE status IN ('queued', 'running') AND owner_key = $3 RETURNING id")
              .size());
    }
    return n;
  });
}

// --- sweeps ------------------------------------------------------------------------------------
SweepRecord PostgresStore::create_sweep(NewSweep in) {
  parse_document("spec", in.spec_json);
  check_no_nul("spec", in.spec_json);
  if (in.total < 0) throw ValidationError("total", std::to_string(in.total), ">= 0");
  SweepRecord rec;
  const Timestamp created = in.created_at.value_or(std::chrono::system_clock::now());
  rec.id = impl_->ids.next(created);
  rec.created_at = rec.updated_at = format_utc(created);
  rec.status = in.status;
  rec.spec_json = std::move(in.spec_json);
  rec.total = in.total;
  impl_->transact([&](pqxx::work& tx) {
    Params()
        .add(rec.id).add(rec.created_at).add(rec.updated_at).add(to_string(rec.status)).add(rec.spec_json)
        .add(rec.total).add(impl_->owner_key)
        .exec(tx, "INSERT INTO sweeps (id, created_at, updated_at, status, spec, total, done, failed, owner_key) "
                  "VALUES ($1, $2, $3, $4, $5, $6, 0, 0, $7)");
  });
  return rec;
}

std::future<void> PostgresStore::update_sweep(const std::string& id, SweepUpdate u) {
  if (u.done && *u.done < 0) throw ValidationError("done", std::to_string(*u.done), ">= 0");
  if (u.failed && *u.failed < 0) throw ValidationError("failed", std::to_string(*u.failed), ">= 0");
  if (u.message) check_no_nul("message", *u.message);
  const std::string at = format_utc(std::chrono::system_clock::now());
  const std::optional<std::string> status = u.status ? std::optional<std::string>(to_string(*u.status)) : std::nullopt;
  try {
    impl_->transact([&](pqxx::work& tx) {
      const auto r = Params()
                         .add(status).add(u.done).add(u.done_add).add(u.failed).add(u.failed_add).add(u.message)
                         .add(at).add(id)
                         .exec(tx,
                               "UPDATE sweeps SET status = coalesce($1, status), done = coalesce($2, done) + $3, "
                               "failed = coalesce($4, failed) + $5, message = coalesce($6, message), updated_at = $7 "
                               "WHERE id = $8 RETURNING id");
      if (r.empty()) throw NotFoundError("sweep", id);
    });
  } catch (const DatabaseError&) {
    if (u.status && *u.status != SweepState::queued && *u.status != SweepState::running) {
      {
        std::lock_guard lock(impl_->unrecorded_mutex);
        impl_->unrecorded_sweeps[id] = UnrecordedSweep{*status, at, u.message};
      }
      impl_->retry_wake.notify_all();
    }
    std::promise<void> p;
    p.set_exception(std::current_exception());
    return p.get_future();
  } catch (...) {
    std::promise<void> p;
    p.set_exception(std::current_exception());
    return p.get_future();
  }
  return ready_void();
}

std::optional<SweepRecord> PostgresStore::get_sweep(const std::string& id) const {
  auto rec = impl_->read([&](pqxx::work& tx) -> std::optional<SweepRecord> {
    const auto rows = Params().add(id).exec(tx, std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE id = $1");
    if (rows.empty()) return std::nullopt;
    return read_sweep(rows[0]);
  });
  if (rec) impl_->attach(*rec);
  return rec;
}

std::vector<SweepRecord> PostgresStore::list_sweeps(std::size_t limit) const {
  if (limit < 1 || limit > kMaxListLimit)
    throw QueryError("limit", std::to_string(limit), "1 <= limit <= " + std::to_string(kMaxListLimit));
  auto out = impl_->read([&](pqxx::work& tx) {
    std::vector<SweepRecord> v;
    for (const auto& row : Params().add(static_cast<std::int64_t>(limit)).exec(
             tx, std::string("SELECT ") + kSweepColumns + " FROM sweeps ORDER BY created_at DESC, id DESC LIMIT $1::bigint"))
      v.push_back(read_sweep(row));
    return v;
  });
  for (auto& s : out) impl_->attach(s);
  return out;
}

std::future<void> PostgresStore::put_sweep_report(const std::string& id, std::string report_json) {
  parse_document("report", report_json);
  check_no_nul("report", report_json);
  return as_future<void>([&] {
    impl_->transact([&](pqxx::work& tx) {
      if (Params().add(id).exec(tx, "SELECT 1 FROM sweeps WHERE id = $1").empty()) throw NotFoundError("sweep", id);
      Params().add(id).add(report_json).exec(
          tx, "INSERT INTO sweep_reports (sweep_id, report) VALUES ($1, $2) "
              "ON CONFLICT (sweep_id) DO UPDATE SET report = EXCLUDED.report");
    });
  });
}

std::optional<std::string> PostgresStore::get_sweep_report(const std::string& id) const {
  return impl_->read([&](pqxx::work& tx) -> std::optional<std::string> {
    const auto rows = Params().add(id).exec(tx, "SELECT report FROM sweep_reports WHERE sweep_id = $1");
    if (rows.empty()) return std::nullopt;
    return std::string(rows[0][0].c_str());
  });
}

// --- the shared queue ----------------------------------------------------------------------------
std::optional<ClaimedRun> PostgresStore::claim_run() {
  const std::string now = format_utc(std::chrono::system_clock::now());
  return impl_->transact([&](pqxx::work& tx) -> std::optional<ClaimedRun> {
    const auto rows = Params().add(now).add(impl_->owner_key).exec(
        tx,
        "UPDATE runs r SET status = 'running', started_at = $1, owner_key = $2, attempts = r.attempts + 1 "
        "WHERE r.id = (SELECT q.id FROM runs q WHERE q.status = 'queued' AND q.runner = 'pool' "
        "ORDER BY q.created_at, q.id FOR UPDATE SKIP LOCKED LIMIT 1) "
        "RETURNING r.id, r.attempts, (SELECT d.normalized_request FROM run_documents d WHERE d.run_id = r.id)");
    if (rows.empty()) return std::nullopt;
    ClaimedRun c;
    c.id = rows[0][0].c_str();
    c.attempt = rows[0][1].as<int>();
    c.normalized_request_json = rows[0][2].c_str();
    return c;
  });
}

bool PostgresStore::is_cancelled(const std::string& id) {
  return impl_->read([&](pqxx::work& tx) {
    const auto rows = Params().add(id).exec(tx, "SELECT status FROM runs WHERE id = $1");
    return rows.empty() || std::string(rows[0][0].c_str()) == "cancelled";
  });
}

std::int64_t PostgresStore::requeue_orphans() {
  const std::string now = format_utc(std::chrono::system_clock::now());
  return impl_->transact([&](pqxx::work& tx) {
    std::int64_t n = 0;
    for (const auto& row : tx.exec("SELECT DISTINCT owner_key FROM runs WHERE status = 'running' AND runner = 'pool'")) {
      if (row[0].is_null()) continue;
      const auto key = row[0].as<std::int64_t>();
      if (key == impl_->owner_key) continue;
      if (!tx.exec_params1("SELECT pg_try_advisory_xact_lock($1)", key)[0].as<bool>()) continue;  // alive
      n += static_cast<std::int64_t>(
          Params().add(key).exec(tx, "UPDATE runs SET status = 'queued', started_at = NULL, owner_key = NULL "
                                     "WHERE status = 'running' AND runner = 'pool' AND owner_key = $1 AND attempts < 2 "
                                     "RETURNING id").size());
      const auto failed = Params().add(now).add("failed: its worker ended while running it, on both attempts").add(key).exec(
          tx, "UPDATE runs SET status = 'failed', finished_at = $1, message = $2 "
              "WHERE status = 'running' AND runner = 'pool' AND owner_key = $3 RETURNING id");
      for (const auto& f : failed) Impl::count_in_sweep(tx, f[0].c_str(), "failed", now);
      n += static_cast<std::int64_t>(failed.size());
    }
    return n;
  });
}

bool PostgresStore::integrity_check(std::vector<std::string>* problems) const {
  std::vector<std::string> found = impl_->read([](pqxx::work& tx) {
    std::vector<std::string> f;
    for (const auto& row : tx.exec("SELECT run_id FROM run_documents d WHERE NOT EXISTS (SELECT 1 FROM runs r WHERE r.id = d.run_id)"))
      f.push_back(std::string("run_documents row without a run: ") + row[0].c_str());
    for (const auto& row : tx.exec("SELECT id FROM runs r WHERE NOT EXISTS (SELECT 1 FROM run_documents d WHERE d.run_id = r.id)"))
      f.push_back(std::string("run without its documents: ") + row[0].c_str());
    for (const auto& row : tx.exec(
             "SELECT run_id FROM samples WHERE length(data) <> 8 * row_count * json_array_length(columns::json)"))
      f.push_back(std::string("samples whose size does not match their row count: run ") + row[0].c_str());
    return f;
  });
  if (problems) *problems = found;
  return found.empty();
}

}  // namespace eelab::db
