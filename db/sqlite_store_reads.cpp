// The reads of the SQLite store (db/sqlite_store.hpp): one run, the list of runs (planned by
// db/internal/query_plan on the whitelisted fields and their indices), a run's samples, sweeps
// and their reports, and the integrity check. Each takes a connection from the reader pool
// (db/internal/sqlite_readers) and maps rows with db/internal/sqlite_rows; nothing here waits
// for the writer except the integrity check of the free-text index.
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "db/internal/codec.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/sqlite_rows.hpp"
#include "db/internal/sqlite_store_impl.hpp"
#include "db/internal/validation.hpp"

namespace eelab::db {

namespace {

using detail::index_of;
using detail::kDocColumns;
using detail::kDocJoin;
using detail::kRunColumns;
using detail::read_run;
using detail::read_sweep;
using detail::Writer;
using nlohmann::json;

}  // namespace

std::optional<RunRecord> SqliteStore::get_run(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_run;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  RunRecord rec = read_run(s, true);
  impl_->attach_progress(rec);
  return rec;
}

RunPage SqliteStore::list_runs(const RunQuery& query) const {
  const detail::ListPlan plan = detail::plan_list(query);
  const std::string select_columns =
      std::string("SELECT ") + detail::kListColumns + (query.include_documents ? kDocColumns : "");

  RunPage page;
  const bool resume_in_null_phase = plan.cursor && plan.cursor->null_phase;
  std::size_t value_rows = 0;
  {
    auto r = impl_->reader();
    sql::Transaction read(r->conn, sql::Transaction::Mode::deferred);  // one snapshot for count and items

    // The tag filter is read from run_tags (IN) for the count; for the page see `walk` below.
    std::vector<std::string> conditions = plan.conditions;
    std::vector<sql::Value> binds = plan.binds;
    const std::string tag_in = "r.id IN (SELECT t.run_id FROM run_tags t WHERE t.tag = ?)";
    if (plan.tag) {
      conditions.push_back(tag_in);
      binds.push_back(*plan.tag);
    }
    if (plan.tag && plan.conditions.empty()) {  // the tag alone: its rows in run_tags are the count
      auto& n = r->cached("SELECT count(*) FROM run_tags WHERE tag = ?");
      sql::Reset reset_n(n);
      n.bind(1, *plan.tag);
      page.total = n.step() ? n.int64(0) : 0;
    } else {
      auto& s = r->cached("SELECT count(*) FROM runs r" + detail::where_clause(conditions));
      sql::Reset reset(s);
      int i = 1;
      for (const auto& v : binds) s.bind(i++, v);
      if (s.step()) page.total = s.int64(0);
    }
    std::int64_t runs = 0;  // ~ the number of runs (max(seq) is one index step, count(*) a scan)
    {
      auto& m = r->cached("SELECT coalesce(max(seq), 0) FROM runs");
      sql::Reset reset_m(m);
      runs = m.step() ? m.int64(0) : 0;
    }
    // Which index answers the page. Walking the sort index and filtering costs about
    // limit * runs / matches rows; reading the matches through a filter's index and sorting them
    // costs about `matches`. The count is known, so the cheaper plan is forced when the walk wins
    // (the planner's estimates are often far off for such combinations); otherwise SQLite picks.
    // A tag filter follows: probed per row (EXISTS) on a walk, read from run_tags (IN) otherwise.
    const std::int64_t page_rows = static_cast<std::int64_t>(plan.limit + 1);
    const bool walk = !plan.conditions.empty() || plan.tag ? page.total * page.total > page_rows * runs : false;
    if (walk && plan.tag) conditions.back() = "EXISTS (SELECT 1 FROM run_tags t WHERE t.tag = ? AND t.run_id = r.id)";
    const std::string select = select_columns + " FROM runs r" + (walk ? " INDEXED BY " + index_of(*plan.sort) : "") +
                               (query.include_documents ? kDocJoin : "");

    // Keyset pages in up to two phases (detail::page_phases).
    const std::size_t want = plan.limit + 1;  // one more than a page tells whether there is a next
    page.items.reserve(want);
    for (const auto& phase : detail::page_phases(plan, conditions, false)) {
      if (!phase.with_values && page.items.size() >= want) break;
      auto& s = r->cached(select + phase.sql);
      sql::Reset reset(s);
      int i = 1;
      for (const auto& v : binds) s.bind(i++, v);
      for (const auto& v : phase.binds) s.bind(i++, v);
      s.bind(i, static_cast<std::int64_t>(want - page.items.size()));
      while (s.step()) page.items.push_back(read_run(s, query.include_documents));
      if (phase.with_values) value_rows = page.items.size();
    }
    read.commit();
  }  // the connection goes back to the pool

  if (page.items.size() > plan.limit) {
    page.items.resize(plan.limit);
    const std::size_t last = plan.limit - 1;
    const detail::Cursor c = detail::cursor_after(page.items[last], plan, resume_in_null_phase || last >= value_rows);
    page.next_cursor = detail::encode_cursor(c);
  }
  for (auto& item : page.items) impl_->attach_progress(item);
  return page;
}

// PRAGMA data_version changes, for one connection, whenever another connection has committed
// (this store's writer, another process). Each reader keeps the last value it saw, and a reader
// that sees a new one moves the store's generation on. So a commit moves the generation before
// any later list_version() returns (on the reader that sees it first), and a page read on a
// snapshot older than that commit is keyed by a generation taken before the move: keys of
// stale pages are never handed out again. A new connection moves it on too (it has seen nothing).
std::optional<std::uint64_t> SqliteStore::list_version() const {
  auto r = impl_->reader();
  auto& s = r->data_version;
  sql::Reset reset(s);
  const std::int64_t seen = s.step() ? s.int64(0) : -1;
  if (seen != r->seen_data_version || seen < 0) {
    r->seen_data_version = seen;
    return ++impl_->list_generation;
  }
  return impl_->list_generation.load();
}

std::optional<SampleTable> SqliteStore::get_samples(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_samples;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  SampleTable t;
  for (const auto& c : json::parse(s.text(0))) t.columns.push_back(c.get<std::string>());
  const auto data = s.blob(2);
  t.values = detail::unpack_doubles(data.data(), data.size());
  return t;
}

std::optional<SweepRecord> SqliteStore::get_sweep(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_sweep;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  SweepRecord rec = read_sweep(s);
  impl_->attach_unrecorded(rec);
  return rec;
}

std::vector<SweepRecord> SqliteStore::list_sweeps(std::size_t limit) const {
  if (limit < 1 || limit > kMaxListLimit)
    throw QueryError("limit", std::to_string(limit), "1 <= limit <= " + std::to_string(kMaxListLimit));
  auto r = impl_->reader();
  auto& s = r->list_sweeps;
  sql::Reset reset(s);
  s.bind(1, static_cast<std::int64_t>(limit));
  std::vector<SweepRecord> out;
  while (s.step()) {
    out.push_back(read_sweep(s));
    impl_->attach_unrecorded(out.back());
  }
  return out;
}

std::optional<std::string> SqliteStore::get_sweep_report(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_report;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

// --- maintenance -------------------------------------------------------------------------------
bool SqliteStore::integrity_check(std::vector<std::string>* problems) const {
  std::vector<std::string> found;
  {
    auto r = impl_->reader();
    const auto integrity = sql::query_texts(r->conn, "PRAGMA integrity_check");
    if (integrity.size() != 1 || integrity[0] != "ok") found = integrity;
    sql::Statement s(r->conn, "PRAGMA foreign_key_check", false);
    sql::Reset reset(s);
    while (s.step())
      found.push_back("foreign key violation in " + s.text(0) + " rowid " + s.text(1) + " -> " + s.text(2));
  }
  // The free-text index against its content: FTS5's check is spelled as an INSERT (it changes
  // nothing), so it runs on the writer.
  try {
    impl_->enqueue<void>([](Writer& w) { w.conn.exec("INSERT INTO run_text (run_text) VALUES ('integrity-check')"); })
        .get();
  } catch (const std::exception& e) {
    found.push_back(std::string("run_text: ") + e.what());
  }
  if (problems) *problems = found;
  return found.empty();
}

}  // namespace eelab::db
