// The reads of the PostgreSQL store (db/postgres_store.hpp): one run, the list of runs (planned by
// db/internal/query_plan, its placeholders numbered for PostgreSQL), a run's samples, sweeps and
// their reports, and the integrity check. Each runs in one transaction on a pooled connection
// (db/internal/postgres_pool) and maps rows with db/internal/postgres_rows.
#include <nlohmann/json.hpp>

#include "db/internal/codec.hpp"
#include "db/internal/postgres_rows.hpp"
#include "db/internal/postgres_store_impl.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/validation.hpp"

namespace eelab::db {

namespace {

using detail::pg::kDocColumns;
using detail::pg::kDocJoin;
using detail::pg::kRunColumns;
using detail::pg::kSweepColumns;
using detail::pg::numbered;
using detail::pg::Params;
using detail::pg::read_run;
using detail::pg::read_sweep;
using nlohmann::json;

}  // namespace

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
  const std::string select = std::string("SELECT ") + detail::kListColumns +
                             (query.include_documents ? kDocColumns : "") + " FROM runs r" +
                             (query.include_documents ? kDocJoin : "");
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
      page.total = p.exec(tx, numbered("SELECT count(*) FROM runs r" + detail::where_clause(conditions)))[0][0]
                       .as<std::int64_t>();
    }
    const std::size_t want = plan.limit + 1;
    for (const auto& phase : detail::page_phases(plan, conditions, true)) {
      if (!phase.with_values && page.items.size() >= want) break;
      Params p;
      for (const auto& v : binds) p.add(v);
      for (const auto& v : phase.binds) p.add(v);
      p.add(static_cast<std::int64_t>(want - page.items.size()));
      for (const auto& row : p.exec(tx, numbered(select + phase.sql)))
        page.items.push_back(read_run(row, query.include_documents));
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
    if (data.size() % 8 != 0 ||
        (!t.columns.empty() && data.size() / 8 != rows[0][1].as<std::size_t>() * t.columns.size()))
      throw DatabaseError("PostgreSQL: samples of run " + id + " do not match their row count",
                          "the stored data is damaged", false);
    t.values = detail::unpack_doubles(data.data(), data.size());
    return t;
  });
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
    for (const auto& row : Params()
                               .add(static_cast<std::int64_t>(limit))
                               .exec(tx, std::string("SELECT ") + kSweepColumns +
                                             " FROM sweeps ORDER BY created_at DESC, id DESC LIMIT $1::bigint"))
      v.push_back(read_sweep(row));
    return v;
  });
  for (auto& s : out) impl_->attach(s);
  return out;
}

std::optional<std::string> PostgresStore::get_sweep_report(const std::string& id) const {
  return impl_->read([&](pqxx::work& tx) -> std::optional<std::string> {
    const auto rows = Params().add(id).exec(tx, "SELECT report FROM sweep_reports WHERE sweep_id = $1");
    if (rows.empty()) return std::nullopt;
    return std::string(rows[0][0].c_str());
  });
}

bool PostgresStore::integrity_check(std::vector<std::string>* problems) const {
  std::vector<std::string> found = impl_->read([](pqxx::work& tx) {
    std::vector<std::string> f;
    for (const auto& row :
         tx.exec("SELECT run_id FROM run_documents d WHERE NOT EXISTS (SELECT 1 FROM runs r WHERE r.id = d.run_id)"))
      f.push_back(std::string("run_documents row without a run: ") + row[0].c_str());
    for (const auto& row :
         tx.exec("SELECT id FROM runs r WHERE NOT EXISTS (SELECT 1 FROM run_documents d WHERE d.run_id = r.id)"))
      f.push_back(std::string("run without its documents: ") + row[0].c_str());
    for (const auto& row :
         tx.exec("SELECT run_id FROM samples WHERE length(data) <> 8 * row_count * json_array_length(columns::json)"))
      f.push_back(std::string("samples whose size does not match their row count: run ") + row[0].c_str());
    return f;
  });
  if (problems) *problems = found;
  return found.empty();
}

}  // namespace eelab::db
