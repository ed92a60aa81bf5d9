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
#include "db/records.hpp"

namespace eelab::db::detail::pg {

inline constexpr const char* kRunColumns =
    "r.id, r.robot, r.status, r.created_at, r.started_at, r.finished_at, r.version, r.request_hash, "
    "r.idempotency_key, r.sweep_id, r.tags, r.note, r.message, "
    "r.links, r.pattern, r.alpha_deg, r.omega_deg_s, r.delta_deg, r.gamma_deg, r.tau_x_n, r.solver_method, r.rtol, "
    "r.distance_m, r.time_s, r.energy_j, r.cot, r.mean_power_w, r.mean_speed_m_s, r.energy_balance_residual, "
    "(SELECT s.row_count FROM samples s WHERE s.run_id = r.id)";
inline constexpr int kDocColumn = 30;
inline constexpr const char* kDocColumns = ", d.request, d.normalized_request, d.result";
inline constexpr const char* kDocJoin = " LEFT JOIN run_documents d ON d.run_id = r.id";
inline constexpr const char* kSweepColumns = "id, created_at, updated_at, status, spec, total, done, failed, message";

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
