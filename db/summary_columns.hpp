#pragma once
// The summary columns of a run (issue 15): one table that the stores' SQL (the INSERT and finish
// binds, the SELECT lists and row reads of both backends), the list query's filters and sort
// fields, and the server's summary JSON all iterate. A column's name is its SQL column, its JSON
// key and its filter/sort field. The schema's migrations are fixed history, so they spell the
// columns out; tests/db/summary_columns_test.cpp checks the migrated schema of both backends
// against this table. Adding a column: a migration step in each backend, a member of
// RunSummary (db/records.hpp), a row here, and where it comes from in db/summary.cpp.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "db/records.hpp"

namespace eelab::db {

struct SummaryColumn {
  using Member = std::variant<std::optional<std::int64_t> RunSummary::*, std::optional<double> RunSummary::*,
                              std::optional<std::string> RunSummary::*>;
  std::string_view name;  // SQL column = JSON key = filter and sort field
  Member member;
  bool from_result;  // written when the run finishes (else when it is created, from the request)
  bool ranged;       // a list filter (min/max) and sort field, with its index (schema version 2)
};

inline constexpr std::array<SummaryColumn, 16> kSummaryColumns{{
    {"links", &RunSummary::links, false, true},
    {"pattern", &RunSummary::pattern, false, false},
    {"alpha_deg", &RunSummary::alpha_deg, false, true},
    {"omega_deg_s", &RunSummary::omega_deg_s, false, true},
    {"delta_deg", &RunSummary::delta_deg, false, true},
    {"gamma_deg", &RunSummary::gamma_deg, false, true},
    {"tau_x_n", &RunSummary::tau_x_n, false, true},
    {"solver_method", &RunSummary::solver_method, false, false},
    {"rtol", &RunSummary::rtol, false, true},
    {"distance_m", &RunSummary::distance_m, true, true},
    {"time_s", &RunSummary::time_s, true, true},
    {"energy_j", &RunSummary::energy_j, true, true},
    {"cot", &RunSummary::cot, true, true},
    {"mean_power_w", &RunSummary::mean_power_w, true, true},
    {"mean_speed_m_s", &RunSummary::mean_speed_m_s, true, true},
    {"energy_balance_residual", &RunSummary::energy_balance_residual, true, true},
}};

// Calls f(column, value) for each column of `s` in table order; `value` is the member's
// std::optional (int64, double or string), const or not as `s` is.
template <class Summary, class F>
void for_each_summary_column(Summary& s, F&& f) {
  for (const SummaryColumn& c : kSummaryColumns) std::visit([&](auto member) { f(c, s.*member); }, c.member);
}

enum class Written { at_creation, at_finish, any };

constexpr bool written(const SummaryColumn& c, Written w) {
  return w == Written::any || c.from_result == (w == Written::at_finish);
}

// The columns `w`, comma-separated, each as prefix + name + suffix: summary_column_list(
// Written::at_finish, " = ?") is "distance_m = ?, time_s = ?, …".
inline std::string summary_column_list(Written w, std::string_view suffix = "", std::string_view prefix = "") {
  std::string out;
  for (const SummaryColumn& c : kSummaryColumns) {
    if (!written(c, w)) continue;
    if (!out.empty()) out += ", ";
    out.append(prefix).append(c.name).append(suffix);
  }
  return out;
}

constexpr int summary_column_count(Written w) {
  int n = 0;
  for (const SummaryColumn& c : kSummaryColumns) n += written(c, w);
  return n;
}

}  // namespace eelab::db
