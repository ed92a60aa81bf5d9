#include "db/internal/query_plan.hpp"

#include <cmath>
#include <type_traits>
#include <nlohmann/json.hpp>

#include "db/internal/codec.hpp"
#include "db/summary_columns.hpp"

namespace eelab::db::detail {

namespace {

std::string join_names(bool (*pick)(const FieldInfo&)) {
  std::string out;
  for (const auto& f : fields())
    if (pick(f)) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

void check_length(const std::optional<std::string>& v, const char* field, std::size_t max) {
  if (v && v->size() > max) throw QueryError(field, *v, "at most " + std::to_string(max) + " bytes");
}

std::string format_number(double v) {
  nlohmann::json j = v;
  return j.dump();
}

}  // namespace

const std::vector<FieldInfo>& fields() {
  using T = FieldType;
  // name, type, nullable, sortable, range. The sortable ones each have an index (field, id).
  // Then every ranged summary column (db/summary_columns.hpp), nullable.
  static const std::vector<FieldInfo> kFields = [] {
    std::vector<FieldInfo> f = {
        {"id", T::text, false, true, false},
        {"created_at", T::text, false, true, false},
        {"started_at", T::text, true, true, false},
        {"finished_at", T::text, true, true, false},
    };
    RunSummary types;  // only the members' types are read
    for_each_summary_column(types, [&](const SummaryColumn& c, const auto& value) {
      using V = typename std::decay_t<decltype(value)>::value_type;
      const FieldType t = std::is_same_v<V, std::int64_t> ? T::integer : std::is_same_v<V, double> ? T::real : T::text;
      if (c.ranged) f.push_back({c.name, t, true, true, true});
    });
    return f;
  }();
  return kFields;
}

const FieldInfo* find_field(std::string_view name) {
  for (const auto& f : fields())
    if (f.name == name) return &f;
  return nullptr;
}

std::string encode_cursor(const Cursor& c) {
  nlohmann::json v;
  switch (c.value.index()) {
    case 1: v = std::get<std::int64_t>(c.value); break;
    case 2: v = std::get<double>(c.value); break;
    case 3: v = std::get<std::string>(c.value); break;
    default: v = nullptr;
  }
  const nlohmann::json j = nlohmann::json::array({c.field, c.desc ? 1 : 0, c.null_phase ? 1 : 0, v, c.id});
  return base64url_encode(j.dump());
}

Cursor decode_cursor(const std::string& text, const FieldInfo& sort, bool desc) {
  const std::string rule = "a next_cursor returned for the same sort";
  const auto bytes = base64url_decode(text);
  if (!bytes) throw QueryError("cursor", text, rule + " (not base64url)");
  const auto j = nlohmann::json::parse(*bytes, nullptr, false);
  if (!j.is_array() || j.size() != 5 || !j[0].is_string() || !j[1].is_number_integer() || !j[2].is_number_integer() ||
      !j[4].is_string())
    throw QueryError("cursor", text, rule + " (malformed)");
  Cursor c;
  c.field = j[0].get<std::string>();
  c.desc = j[1].get<int>() != 0;
  c.null_phase = j[2].get<int>() != 0;
  c.id = j[4].get<std::string>();
  if (c.field != sort.name || c.desc != desc)
    throw QueryError("cursor", text,
                     rule + " (it was issued for sort=" + (c.desc ? "-" : "") + c.field +
                         ", not sort=" + (desc ? "-" : "") + std::string(sort.name) + ")");
  const auto& v = j[3];
  if (c.null_phase) {
    if (!v.is_null() || !sort.nullable) throw QueryError("cursor", text, rule + " (malformed)");
  } else if (sort.type == FieldType::text && v.is_string()) {
    c.value = v.get<std::string>();
  } else if (sort.type == FieldType::integer && v.is_number_integer()) {
    c.value = v.get<std::int64_t>();
  } else if (sort.type == FieldType::real && v.is_number()) {
    c.value = v.get<double>();
  } else {
    throw QueryError("cursor", text, rule + " (malformed)");
  }
  return c;
}

std::string like_substring(std::string_view text) {
  std::string out = "%";
  for (char ch : text) {
    if (ch == '%' || ch == '_' || ch == '\\') out += '\\';
    out += ch;
  }
  out += '%';
  return out;
}

std::string where_clause(const std::vector<std::string>& conditions, const std::vector<std::string>& extra) {
  std::string out;
  for (const auto* list : {&conditions, &extra})
    for (const auto& c : *list) out += (out.empty() ? " WHERE " : " AND ") + c;
  return out;
}

ListPlan plan_list(const RunQuery& q, TextSearch text_search) {
  ListPlan p;
  auto add = [&](std::string cond, sql::Value v) {
    p.conditions.push_back(std::move(cond));
    p.binds.push_back(std::move(v));
  };

  if (q.robot) {
    // Which robots exist is the registry's (the server checks the filter against it); the store
    // keeps any name of 1 to 64 bytes, so a longer or empty one matches nothing and is refused.
    if (q.robot->empty() || q.robot->size() > 64) throw QueryError("robot", *q.robot, "a robot name, 1 to 64 bytes");
    add("r.robot = ?", *q.robot);
  }
  if (q.status) {
    if (!parse_run_state(*q.status))
      throw QueryError("status", *q.status,
                       "one of queued, running, completed, time_limit, diverged, cancelled, failed");
    add("r.status = ?", *q.status);
  }
  if (q.links) add("r.links = ?", *q.links);
  check_length(q.pattern, "pattern", 64);
  if (q.pattern) add("r.pattern = ?", *q.pattern);
  check_length(q.solver_method, "solver_method", 64);
  if (q.solver_method) add("r.solver_method = ?", *q.solver_method);
  check_length(q.sweep_id, "sweep_id", 64);
  if (q.sweep_id) add("r.sweep_id = ?", *q.sweep_id);
  check_length(q.tag, "tag", 64);
  p.tag = q.tag;  // the store picks how to test it (see SqliteStore::list_runs)
  check_length(q.text, "q", 200);
  if (q.text && !q.text->empty()) {
    for (char ch : *q.text)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) throw QueryError("q", *q.text, "no control characters");
    // run_text holds the note and the tags, one per line; q has no newline, so a match lies
    // within the note or within one tag. Three characters or more: the trigram index.
    std::size_t chars = 0;
    for (char ch : *q.text) chars += (static_cast<unsigned char>(ch) & 0xc0) != 0x80;
    if (text_search == TextSearch::ilike) {
      p.conditions.push_back(
          "(r.note ILIKE ? ESCAPE '\\' OR EXISTS (SELECT 1 FROM run_tags t WHERE t.run_id = r.id AND t.tag ILIKE ? "
          "ESCAPE '\\'))");
      p.binds.push_back(like_substring(*q.text));
      p.binds.push_back(like_substring(*q.text));
    } else if (chars >= 3) {
      std::string phrase = "\"";
      for (char ch : *q.text) phrase += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      phrase += '"';
      add("r.seq IN (SELECT rowid FROM run_text WHERE run_text MATCH ?)", phrase);
    } else {
      add("r.seq IN (SELECT rowid FROM run_text WHERE run_text.text LIKE ? ESCAPE '\\')", like_substring(*q.text));
    }
  }
  for (const auto& r : q.ranges) {
    const FieldInfo* f = find_field(r.field);
    if (!f || !f->range)
      throw QueryError("range", r.field,
                       "a numeric summary field: " + join_names([](const FieldInfo& x) { return x.range; }));
    const std::string name(f->name);
    if (r.min && !std::isfinite(*r.min)) throw QueryError(name + "_min", format_number(*r.min), "a finite number");
    if (r.max && !std::isfinite(*r.max)) throw QueryError(name + "_max", format_number(*r.max), "a finite number");
    if (r.min && r.max && *r.min > *r.max)
      throw QueryError(name + "_min", format_number(*r.min), "<= " + name + "_max (" + format_number(*r.max) + ")");
    if (r.min) add("r." + name + " >= ?", *r.min);
    if (r.max) add("r." + name + " <= ?", *r.max);
  }
  for (auto [value, field, op] : {std::tuple{&q.created_after, "created_after", " > ?"},
                                  std::tuple{&q.created_before, "created_before", " < ?"}}) {
    if (!*value) continue;
    const auto t = parse_utc(**value);
    if (!t) throw QueryError(field, **value, "an ISO 8601 time such as 2024-05-01T12:00:00Z or 2024-05-01");
    add(std::string("r.created_at") + op, format_utc(*t));
  }

  std::string_view sort = q.sort;
  p.desc = !sort.empty() && sort.front() == '-';
  if (p.desc) sort.remove_prefix(1);
  p.sort = find_field(sort);
  if (!p.sort || !p.sort->sortable)
    throw QueryError("sort", q.sort,
                     "one of " + join_names([](const FieldInfo& x) { return x.sortable; }) + ", with - for descending");
  if (q.limit < 1 || q.limit > kMaxListLimit)
    throw QueryError("limit", std::to_string(q.limit), "1 <= limit <= " + std::to_string(kMaxListLimit));
  p.limit = q.limit;
  if (q.cursor) p.cursor = decode_cursor(*q.cursor, *p.sort, p.desc);
  return p;
}

std::vector<PagePhase> page_phases(const ListPlan& plan, const std::vector<std::string>& conditions, bool typed) {
  const std::string col = "r." + std::string(plan.sort->name);
  const char* dir = plan.desc ? " DESC" : " ASC";
  const std::string after = plan.desc ? " < " : " > ";
  const char* value_cast = !typed                                  ? ""
                           : plan.sort->type == FieldType::text    ? "::text"
                           : plan.sort->type == FieldType::integer ? "::bigint"
                                                                   : "::double precision";
  const std::string id_param = typed ? "?::text" : "?";
  const std::string limit = typed ? " LIMIT ?::bigint" : " LIMIT ?";
  const bool resume_in_null_phase = plan.cursor && plan.cursor->null_phase;
  std::vector<PagePhase> phases;
  if (!resume_in_null_phase) {
    PagePhase p;
    p.with_values = true;
    std::vector<std::string> extra;
    if (plan.sort->nullable) extra.push_back(col + " IS NOT NULL");
    if (plan.cursor) {
      if (plan.sort->name == "id") {
        extra.push_back("r.id" + after + id_param);
        p.binds.push_back(plan.cursor->id);
      } else {
        extra.push_back("(" + col + ", r.id)" + after + "(?" + value_cast + ", " + id_param + ")");
        p.binds.push_back(plan.cursor->value);
        p.binds.push_back(plan.cursor->id);
      }
    }
    const std::string order =
        plan.sort->name == "id" ? std::string(" ORDER BY r.id") + dir : " ORDER BY " + col + dir + ", r.id" + dir;
    p.sql = where_clause(conditions, extra) + order + limit;
    phases.push_back(std::move(p));
  }
  if (plan.sort->nullable) {
    PagePhase p;
    std::vector<std::string> extra{col + " IS NULL"};
    if (resume_in_null_phase) {
      extra.push_back("r.id" + after + id_param);
      p.binds.push_back(plan.cursor->id);
    }
    p.sql = where_clause(conditions, extra) + " ORDER BY r.id" + dir + limit;
    phases.push_back(std::move(p));
  }
  return phases;
}

Cursor cursor_after(const RunRecord& it, const ListPlan& plan, bool null_phase) {
  Cursor c;
  c.field = std::string(plan.sort->name);
  c.desc = plan.desc;
  c.id = it.id;
  c.null_phase = null_phase;
  if (null_phase) return c;
  const std::string_view f = plan.sort->name;
  auto value = [](const auto& v) -> sql::Value { return v ? sql::Value(*v) : sql::Value(); };
  bool found = true;
  if (f == "id") c.value = it.id;
  else if (f == "created_at") c.value = it.created_at;
  else if (f == "started_at") c.value = value(it.started_at);
  else if (f == "finished_at") c.value = value(it.finished_at);
  else found = false;
  for_each_summary_column(it.summary, [&](const SummaryColumn& col, const auto& v) {
    if (!found && col.name == f) {
      c.value = value(v);
      found = true;
    }
  });
  if (!found) throw StoreError("internal: no cursor value for sort field " + std::string(f));
  return c;
}

}  // namespace eelab::db::detail
