#include "server/run_export.hpp"

#include <map>
#include <set>
#include <sstream>

#include "api/csv.hpp"
#include "api/json_text.hpp"
#include "api/run_result_json.hpp"
#include "server/run_service.hpp"
#include "server/run_summary.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {

// Flattens a normalized request into dotted paths ("gait.alpha_deg", "thrust.tau[0]").
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, j);
  }
}

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  return api::csv_field(v.is_string() ? v.get<std::string>() : api::dump_json_text(v));
}

json jsonl_line(const db::RunRecord& r) {
  json line = summary_document(r);
  line["request"] = json::parse(r.normalized_request_json);
  line["result"] = r.result_json && !r.result_json->empty() ? json::parse(*r.result_json) : json(nullptr);
  return line;
}

}  // namespace

BodyChunks runs_csv_body(const db::Store& store, db::RunQuery query) {
  // First pass, here (a store error is still a problem answer): the header's request columns,
  // the union over every matching run, in order of appearance. Only the names are kept.
  struct State {
    std::vector<std::string> columns, param_cols;
    db::RunQuery query;
    db::RunPage page;
    std::size_t next = 0;
    bool header_sent = false, started = false;
  };
  auto st = std::make_shared<State>();
  const json first_summary = summary_document(db::RunRecord{});
  for (auto it = first_summary.begin(); it != first_summary.end(); ++it) st->columns.push_back(it.key());
  std::set<std::string> seen;
  for (db::RunQuery q = query;;) {
    const db::RunPage page = store.list_runs(q);
    for (const auto& r : page.items) {
      std::vector<std::pair<std::string, json>> params;
      flatten(json::parse(r.normalized_request_json), "", params);
      for (const auto& [k, v] : params)
        if (seen.insert(k).second) st->param_cols.push_back(k);
    }
    if (!page.next_cursor) break;
    q.cursor = page.next_cursor;
  }
  st->query = std::move(query);
  // Second pass, a page at a time as the body is sent. A run created meanwhile may appear; a
  // request parameter the header does not name (only possible for such a run) is left out.
  return [st, &store](std::string& piece) {
    std::ostringstream out;
    if (!st->header_sent) {
      for (std::size_t c = 0; c < st->columns.size(); ++c) out << (c ? "," : "") << api::csv_field(st->columns[c]);
      for (const auto& p : st->param_cols) out << "," << api::csv_field("request." + p);
      out << "\r\n";
      st->header_sent = true;
    }
    for (;;) {
      if (!st->started || (st->next == st->page.items.size() && st->page.next_cursor)) {
        if (st->started) st->query.cursor = st->page.next_cursor;
        st->page = store.list_runs(st->query);
        st->next = 0;
        st->started = true;
      }
      for (; st->next < st->page.items.size() && out.tellp() < static_cast<std::streamoff>(kPieceBytes); ++st->next) {
        const db::RunRecord& run = st->page.items[st->next];
        const json s = summary_document(run);
        for (std::size_t c = 0; c < st->columns.size(); ++c) {
          const json& v = s[st->columns[c]];
          out << (c ? "," : "") << csv_cell(v.is_array() ? json(api::dump_json_text(v)) : v);
        }
        std::vector<std::pair<std::string, json>> params;
        flatten(json::parse(run.normalized_request_json), "", params);
        std::map<std::string, json> by_key(params.begin(), params.end());
        for (const auto& p : st->param_cols) {
          auto it = by_key.find(p);
          out << "," << (it == by_key.end() ? "" : csv_cell(it->second));
        }
        out << "\r\n";
      }
      const bool more = st->next < st->page.items.size() || st->page.next_cursor.has_value();
      if (!more || out.tellp() >= static_cast<std::streamoff>(kPieceBytes)) {
        piece += out.str();
        return more;
      }
    }
  };
}

BodyChunks runs_jsonl_body(const db::Store& store, db::RunQuery query, db::RunPage first) {
  struct State {
    db::RunQuery query;
    db::RunPage page;
    std::size_t next = 0;
  };
  auto st = std::make_shared<State>(State{std::move(query), std::move(first), 0});
  return [st, &store](std::string& piece) {
    const std::size_t start = piece.size();
    for (;;) {
      for (; st->next < st->page.items.size() && piece.size() - start < kPieceBytes; ++st->next)
        piece += api::dump_json_text(jsonl_line(st->page.items[st->next])) + "\n";
      if (st->next < st->page.items.size()) return true;
      if (!st->page.next_cursor) return false;
      st->query.cursor = st->page.next_cursor;
      st->page = store.list_runs(st->query);
      st->next = 0;
      if (piece.size() - start >= kPieceBytes) return true;
    }
  };
}

BodyChunks table_csv_body(std::shared_ptr<const db::SampleTable> table, std::size_t every) {
  auto next_row = std::make_shared<std::size_t>(0);
  auto header_sent = std::make_shared<bool>(false);
  return [table, every, next_row, header_sent](std::string& piece) {
    std::ostringstream out;
    if (!*header_sent) {
      api::write_table_csv_header(out, table->columns);
      *header_sent = true;
    }
    const std::size_t nc = table->columns.size(), rows = table->rows();
    const std::size_t row_bytes = 20 * nc + 1;  // %.17g numbers and commas: at most about this
    const std::size_t batch = std::max<std::size_t>(1, kPieceBytes / row_bytes);
    const std::size_t last = std::min(rows, *next_row + batch);
    api::write_table_csv_rows(out, nc, table->values, every, *next_row, last);
    *next_row = last;
    piece += out.str();
    return *next_row < rows;
  };
}

BodyChunks table_json_body(std::shared_ptr<const db::SampleTable> table, std::size_t every) {
  // Exactly the document {"columns": ..., "rows": ...} as json_response writes it, row by row.
  auto next_row = std::make_shared<std::size_t>(0);
  auto first_kept = std::make_shared<bool>(true);
  auto header_sent = std::make_shared<bool>(false);
  if (every == 0) every = 1;
  return [table, every, next_row, first_kept, header_sent](std::string& piece) {
    if (!*header_sent) {
      piece += "{\"columns\":" + api::dump_json_text(json(table->columns)) + ",\"rows\":[";
      *header_sent = true;
    }
    const std::size_t start = piece.size(), nc = table->columns.size(), rows = table->rows();
    std::vector<double> row(nc);
    for (; *next_row < rows && piece.size() - start < kPieceBytes; ++*next_row) {
      const std::size_t r = *next_row;
      if (r % every != 0 && r + 1 != rows) continue;
      std::copy(table->values.begin() + static_cast<std::ptrdiff_t>(r * nc),
                table->values.begin() + static_cast<std::ptrdiff_t>((r + 1) * nc), row.begin());
      if (!*first_kept) piece += ',';
      piece += api::dump_json_text(json(row));
      *first_kept = false;
    }
    if (*next_row < rows) return true;
    piece += "]}";
    return false;
  };
}

}  // namespace eelab::server
