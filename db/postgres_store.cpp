// The PostgreSQL store (db/postgres_store.hpp), its opening and its writes: connecting,
// migrating and taking the owner lock, each write's validation and its transaction, finish_run's
// failure record in place of a result that cannot be stored. The sweeps' writes are
// db/postgres_store_sweeps.cpp, the shared queue of `eelab worker` db/postgres_job_queue.cpp,
// the reads db/postgres_store_reads.cpp; the store's state is db/internal/postgres_store_impl.hpp.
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
#include "db/internal/postgres_pool.hpp"
#include "db/internal/postgres_rows.hpp"
#include "db/internal/postgres_schema.hpp"
#include "db/internal/postgres_store_impl.hpp"
#include "db/internal/postgres_write.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/validation.hpp"
#include "db/open_store.hpp"
#include "db/summary.hpp"
#include "db/summary_columns.hpp"

namespace eelab::db {

namespace {

using detail::check_samples;
using detail::check_text;
using detail::checked_tags;
using detail::parse_document;
using detail::pg::as_future;
using detail::pg::check_no_nul;
using detail::pg::Params;
using detail::pg::ready_void;
using detail::pg::Unrecorded;
using detail::pg::UnrecordedSweep;
using nlohmann::json;

}  // namespace

// -----------------------------------------------------------------------------------------------

// -----------------------------------------------------------------------------------------------
PostgresStore::PostgresStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::shared_ptr<void> PostgresStore::subscribe(StoreListener listener) {
  auto token = impl_->events.subscribe(std::move(listener));
  std::lock_guard lock(impl_->listener_mutex);
  if (!impl_->listener) impl_->listener = std::make_unique<detail::pg::Listener>(impl_->url, impl_->events);
  return token;
}
PostgresStore::~PostgresStore() = default;

int PostgresStore::latest_schema_version() { return detail::postgres_latest_schema_version(); }
int PostgresStore::schema_version() const { return impl_->schema_version; }
std::string PostgresStore::describe() const { return "PostgreSQL " + redacted_url(impl_->url); }

std::unique_ptr<PostgresStore> PostgresStore::open(const std::string& url, PostgresOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->url = url;
  impl->options = options;
  impl->pool.configure(url, options.max_connections, options.acquire_timeout);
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
          Params p;
          p.add(rec.id)
              .add(rec.robot)
              .add(rec.created_at)
              .add(rec.version)
              .add(rec.request_hash)
              .add(rec.idempotency_key)
              .add(rec.sweep_id)
              .add(tags_json)
              .add(rec.note);
          for_each_summary_column(m, [&](const SummaryColumn& c, const auto& value) {
            if (!c.from_result) p.add(value);
          });
          static const std::string insert = detail::pg::numbered(
              "INSERT INTO runs (id, robot, status, created_at, version, request_hash, idempotency_key, sweep_id, "
              "tags, note, " +
              summary_column_list(Written::at_creation) +
              ", owner_key, runner) VALUES (?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?, " +
              detail::placeholders(summary_column_count(Written::at_creation) + 2) +
              ") ON CONFLICT (idempotency_key) DO NOTHING RETURNING id");
          const auto inserted = p.add(for_workers ? std::optional<std::int64_t>() : owner)
                                    .add(for_workers ? "pool" : "server")
                                    .exec(tx, insert);
          if (inserted.empty()) {  // the key is taken (by a committed run)
            const auto existing =
                Params().add(*rec.idempotency_key).exec(tx, "SELECT id FROM runs WHERE idempotency_key = $1");
            if (existing.empty()) throw DatabaseError("PostgreSQL: idempotency key race", "a concurrent write", true);
            throw IdempotencyConflict(impl_->load(tx, existing[0][0].c_str()));
          }
          Params()
              .add(rec.id)
              .add(rec.request_json)
              .add(rec.normalized_request_json)
              .exec(tx, "INSERT INTO run_documents (run_id, request, normalized_request) VALUES ($1, $2, $3)");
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
      const auto r = Params()
                         .add(format_utc(started_at))
                         .add(id)
                         .exec(tx,
                               "UPDATE runs SET status = 'running', started_at = $1 WHERE id = $2 AND status = "
                               "'queued' RETURNING id");
      if (r.empty()) Impl::refuse(tx, id, "queued");
    });
  });
}

std::future<void> PostgresStore::finish_run(const std::string& id, FinishRun f) {
  if (!is_terminal(f.status))
    throw ValidationError("status", to_string(f.status),
                          "a terminal status (completed, time_limit, diverged, cancelled, failed)");
  check_text("message", f.message, 10'000, true);
  check_no_nul("message", f.message);
  RunSummary summary;
  std::optional<std::string> result;
  if (!f.result_json.empty()) {
    const json doc = parse_document("result", f.result_json);
    check_no_nul("result", f.result_json);
    summarize_result(doc, summary);
    if (f.message.empty())
      if (auto it = doc.find("message"); doc.is_object() && it != doc.end() && it->is_string())
        f.message = it->get<std::string>();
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
      Params p;
      p.add(status).add(finished_at).add(message);
      for_each_summary_column(m, [&](const SummaryColumn& c, const auto& value) {
        if (c.from_result) p.add(value);
      });
      // The status twice: the SET and the rule that a cancel may end a claimed run.
      static const std::string finish = detail::pg::numbered(
          "UPDATE runs SET status = ?, finished_at = ?, message = ?, " +
          summary_column_list(Written::at_finish, " = ?") +
          " WHERE id = ? AND status IN ('queued', 'running') AND (runner = 'server' OR ? = 'cancelled' OR "
          "owner_key = ?) RETURNING id");
      const auto r = p.add(id).add(status).add(impl_->owner_key).exec(tx, finish);
      if (r.empty()) Impl::refuse(tx, id, "queued or running (and, on the shared queue, claimed by this process)");
      Params().add(result).add(id).exec(tx, "UPDATE run_documents SET result = $1 WHERE run_id = $2");
      Impl::count_in_sweep(tx, id, status, finished_at);
      if (columns)
        Params().add(id).add(columns).add(rows).add(data_hex).exec(
            tx,
            "INSERT INTO samples (run_id, columns, row_count, data) VALUES ($1, $2, $3, $4::bytea) "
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

RunRecord PostgresStore::patch_run(const std::string& id, const RunPatch& patch) {
  std::optional<std::vector<std::string>> tags;
  if (patch.tags) tags = checked_tags(*patch.tags);
  if (patch.note) {
    check_text("note", *patch.note, 10'000, true);
    check_no_nul("note", *patch.note);
  }
  RunRecord rec = impl_->transact([&](pqxx::work& tx) {
    if (Params().add(id).exec(tx, "SELECT 1 FROM runs WHERE id = $1 FOR UPDATE").empty())
      throw NotFoundError("run", id);
    if (tags) {
      Params().add(json(*tags).dump()).add(id).exec(tx, "UPDATE runs SET tags = $1 WHERE id = $2");
      Params().add(id).exec(tx, "DELETE FROM run_tags WHERE run_id = $1");
      for (const auto& t : *tags)
        Params().add(id).add(t).exec(tx, "INSERT INTO run_tags (run_id, tag) VALUES ($1, $2)");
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
    for (const auto& row : tx.exec("SELECT DISTINCT owner_key FROM (SELECT owner_key FROM runs WHERE status IN "
                                   "('queued', 'running') AND runner = 'server' "
                                   "UNION SELECT owner_key FROM sweeps WHERE status IN ('queued', 'running')) o"))
      if (!row[0].is_null()) {
        const auto key = row[0].as<std::int64_t>();
        if (key == impl_->owner_key) continue;
        if (tx.exec_params1("SELECT pg_try_advisory_xact_lock($1)", key)[0].as<bool>()) dead.push_back(key);
      }
    for (const auto key : dead) {
      n.runs += static_cast<std::int64_t>(
          Params()
              .add(at)
              .add("cancelled: the server stopped before the run finished")
              .add(key)
              .exec(tx,
                    "UPDATE runs SET status = 'cancelled', finished_at = $1, "
                    "message = CASE WHEN message = '' THEN $2 ELSE message END "
                    "WHERE status IN ('queued', 'running') AND runner = 'server' AND owner_key = $3 RETURNING id")
              .size());
      n.sweeps += static_cast<std::int64_t>(
          Params()
              .add(at)
              .add("cancelled: the server stopped before the sweep finished; POST .../resume runs the rest")
              .add(key)
              .exec(tx,
                    "UPDATE sweeps SET status = 'cancelled', updated_at = $1, message = $2 "
                    "WHERE status IN ('queued', 'running') AND owner_key = $3 RETURNING id")
              .size());
    }
    return n;
  });
}

}  // namespace eelab::db
