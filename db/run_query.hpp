#pragma once
// The list query of the run store: filters, sort, keyset pagination. Every name that reaches
// SQL comes from a fixed whitelist; user values are only ever bound as parameters.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "db/records.hpp"

namespace eelab::db {

constexpr std::size_t kMaxListLimit = 500;
constexpr std::size_t kDefaultListLimit = 50;

// Inclusive bounds on one numeric summary field (see range_fields()). A run whose field is
// NULL never matches a range filter.
struct RangeFilter {
  std::string field;
  std::optional<double> min, max;
};

struct RunQuery {
  // Exact matches.
  std::optional<std::string> robot;   // a robot name (the server accepts registered ones only)
  std::optional<std::string> status;  // a RunState name
  std::optional<std::int64_t> links;
  std::optional<std::string> pattern;        // "lateral" | "eel" | "custom"
  std::optional<std::string> solver_method;  // "bdf" | "adams" | "rk45" | "radau"
  std::optional<std::string> sweep_id;
  std::optional<std::string> tag;  // runs that carry exactly this tag
  // Case-insensitive (ASCII) substring of the note or of any tag.
  std::optional<std::string> text;
  std::vector<RangeFilter> ranges;
  // ISO 8601 (see parse_utc); created_after < created_at < created_before, both strict.
  std::optional<std::string> created_after, created_before;

  // A sortable field, "-" in front for descending. Ties are broken by id in the same direction;
  // runs whose field is NULL come last in either direction.
  std::string sort = "-created_at";
  std::size_t limit = kDefaultListLimit;  // 1..500
  std::optional<std::string> cursor;      // next_cursor of the previous page, same sort
  bool include_documents = false;         // fill request/result JSON in the items
};

struct RunPage {
  std::vector<RunRecord> items;
  std::int64_t total = 0;                  // runs matching the filters (all pages)
  std::optional<std::string> next_cursor;  // absent on the last page
};

// The whitelists, for error messages and documentation.
const std::vector<std::string>& sortable_fields();  // id, created_at, ..., cot, ...
const std::vector<std::string>& range_fields();     // numeric summary fields

// Builds a RunQuery from URL query parameters: robot, status, links, pattern, solver_method,
// sweep_id, tag, q (free text), created_after, created_before, sort, limit, cursor,
// include=documents, and <field>_min / <field>_max for every range field.
// Unknown names, repeated names and malformed values throw QueryError.
RunQuery parse_run_query(const std::vector<std::pair<std::string, std::string>>& params);

}  // namespace eelab::db
