#pragma once
// RunQuery -> validated plan: a WHERE clause built only from whitelisted fragments, the values
// to bind to it, the sort column and the decoded cursor. Throws QueryError on bad input.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/internal/sqlite.hpp"
#include "db/run_query.hpp"

namespace eelab::db::detail {

enum class FieldType { text, integer, real };

struct FieldInfo {
  std::string_view name;  // as the API spells it; also the column of runs
  FieldType type;
  bool nullable;  // may be NULL: sorted last, in a second keyset phase
  bool sortable;
  bool range;  // <name>_min / <name>_max
};

const std::vector<FieldInfo>& fields();
const FieldInfo* find_field(std::string_view name);

struct Cursor {
  std::string field;
  bool desc = false;
  bool null_phase = false;  // the last row had a NULL sort value
  sql::Value value;         // the last row's sort value (monostate in the null phase)
  std::string id;           // the last row's id
};
std::string encode_cursor(const Cursor& c);
// Throws QueryError unless `text` is a cursor issued for this sort field and direction.
Cursor decode_cursor(const std::string& text, const FieldInfo& sort, bool desc);

struct ListPlan {
  std::vector<std::string> conditions;  // ANDed; each uses only "?" placeholders
  std::vector<sql::Value> binds;        // one per "?", in order
  std::optional<std::string> tag;       // exact tag filter, not yet in `conditions`
  const FieldInfo* sort = nullptr;
  bool desc = false;
  std::optional<Cursor> cursor;
  std::size_t limit = kDefaultListLimit;
};
// How the free-text filter `q` is answered: SQLite's trigram FTS5 table run_text, or ILIKE on
// the note and on each tag (PostgreSQL). Either way a match lies within the note or one tag.
enum class TextSearch { sqlite_fts5, ilike };
ListPlan plan_list(const RunQuery& q, TextSearch text = TextSearch::sqlite_fts5);

// The keyset phases of one page, both backends: rows with a sort value (ordered by value, id),
// then, for a nullable field, the rows without one (ordered by id); the cursor says where to
// resume. Each phase is the SQL after "SELECT … FROM runs r" (its WHERE over `conditions` plus
// the keyset's own, ORDER BY, "LIMIT ?") and the binds after the conditions' (the LIMIT's is
// the caller's: the rows still wanted). `typed`: the cursor and LIMIT placeholders carry their
// column's type (PostgreSQL: "?::text"); SQLite needs none.
struct PagePhase {
  std::string sql;
  std::vector<sql::Value> binds;
  bool with_values = false;  // the first phase; the null phase runs only if the page is not full
};
std::vector<PagePhase> page_phases(const ListPlan& plan, const std::vector<std::string>& conditions, bool typed);

// The cursor after `last`, the last item of a page (`null_phase`: its sort value was NULL).
Cursor cursor_after(const RunRecord& last, const ListPlan& plan, bool null_phase);

// "WHERE a AND b" (or "") from the plan's conditions plus `extra`.
std::string where_clause(const std::vector<std::string>& conditions, const std::vector<std::string>& extra = {});

// LIKE pattern matching `text` as a substring, with % _ and \ escaped (ESCAPE '\').
std::string like_substring(std::string_view text);

}  // namespace eelab::db::detail
