// Row mapping of the PostgreSQL store (see db/internal/postgres_rows.hpp).
#include "db/internal/postgres_rows.hpp"

#include <cstdio>
#include <type_traits>

#include "db/internal/validation.hpp"

namespace eelab::db::detail::pg {

using detail::kFirstSummaryColumn;
using detail::kSampleRowsColumn;

Params& Params::add(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return add(std::string(buf));
}
Params& Params::add(const sql::Value& v) {
  switch (v.index()) {
    case 1: return add(std::get<std::int64_t>(v));
    case 2: return add(std::get<double>(v));
    case 3: return add(std::get<std::string>(v));
    default: return add(std::optional<std::string>());
  }
}
pqxx::result Params::exec(pqxx::transaction_base& tx, const std::string& sql) const {
  std::vector<const char*> ptrs;
  ptrs.reserve(values_.size());
  for (const auto& v : values_) ptrs.push_back(v ? v->c_str() : nullptr);
  return tx.exec_params(sql, pqxx::prepare::make_dynamic_params(ptrs));
}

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
  r.tags = parse_tags(s[10].c_str());
  r.note = s[11].c_str();
  r.message = s[12].c_str();
  int col = kFirstSummaryColumn;
  for_each_summary_column(r.summary, [&](const SummaryColumn&, auto& value) {
    using T = typename std::decay_t<decltype(value)>::value_type;
    if constexpr (std::is_same_v<T, std::int64_t>) value = opt_int(s[col]);
    else if constexpr (std::is_same_v<T, double>) value = opt_real(s[col]);
    else value = opt_text(s[col]);
    ++col;
  });
  r.sample_rows = opt_int(s[kSampleRowsColumn]).value_or(0);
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

}  // namespace eelab::db::detail::pg
