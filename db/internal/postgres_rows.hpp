#pragma once
// Row mapping of the PostgreSQL store: the column lists every read of a run or a sweep selects,
// the functions turning one result row of those lists into a RunRecord or a SweepRecord (the
// order of the columns and the indices in read_run()/read_sweep() go together), statement
// parameters as text (Params) and the query plan's "?" placeholders as $1, $2, ... (numbered).
// Internal to db/ (includes libpqxx).

#include <cstdint>
#include <optional>
#include <pqxx/pqxx>
#include <string>
#include <vector>

#include "db/internal/sqlite.hpp"  // sql::Value, the query plan's parameters
#include "db/internal/run_columns.hpp"
#include "db/records.hpp"

namespace eelab::db::detail::pg {

using detail::kDocColumn;
using detail::kDocColumns;
using detail::kDocJoin;
using detail::kRunColumns;
using detail::kSweepColumns;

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
  Params& add(double v);
  Params& add(const std::optional<double>& v) { return v ? add(*v) : add(std::optional<std::string>()); }
  Params& add(const sql::Value& v);
  pqxx::result exec(pqxx::transaction_base& tx, const std::string& sql) const;

 private:
  std::vector<std::optional<std::string>> values_;
};

// The query plan's "?" placeholders as $1, $2, ... (outside quoted literals).
std::string numbered(const std::string& sql);

std::optional<std::string> opt_text(const pqxx::field& f);
std::optional<double> opt_real(const pqxx::field& f);
std::optional<std::int64_t> opt_int(const pqxx::field& f);

// One row of kRunColumns (followed by kDocColumns when `docs`).
RunRecord read_run(const pqxx::row& s, bool docs);
// One row of kSweepColumns.
SweepRecord read_sweep(const pqxx::row& s);

}  // namespace eelab::db::detail::pg
