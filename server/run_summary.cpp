#include "server/run_summary.hpp"

#include <algorithm>
#include <vector>

#include "db/summary_columns.hpp"
#include "server/http_message.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {

// One key of a summary: the record's own fields, then every summary column (db/summary_columns.hpp).
struct SummaryKey {
  std::string_view name;
  void (*write)(api::JsonWriter&, const db::RunRecord&);  // a record field; null for a column
  const db::SummaryColumn* column;
};

// The keys in ascending order, as nlohmann's dump() writes an object.
const std::vector<SummaryKey>& sorted_keys() {
  static const std::vector<SummaryKey> keys = [] {
    using W = api::JsonWriter;
    using R = db::RunRecord;
    std::vector<SummaryKey> k = {
        {"id", [](W& w, const R& r) { w.value(r.id); }, nullptr},
        {"status", [](W& w, const R& r) { w.value(db::to_string(r.status)); }, nullptr},
        {"robot", [](W& w, const R& r) { w.value(r.robot); }, nullptr},
        {"created_at", [](W& w, const R& r) { w.value(r.created_at); }, nullptr},
        {"started_at", [](W& w, const R& r) { w.value(r.started_at); }, nullptr},
        {"finished_at", [](W& w, const R& r) { w.value(r.finished_at); }, nullptr},
        {"sweep_id", [](W& w, const R& r) { w.value(r.sweep_id); }, nullptr},
        {"tags", [](W& w, const R& r) { w.value(r.tags); }, nullptr},
        {"note", [](W& w, const R& r) { w.value(r.note); }, nullptr},
        {"request_hash", [](W& w, const R& r) { w.value(r.request_hash); }, nullptr},
        {"version", [](W& w, const R& r) { w.value(r.version); }, nullptr},
    };
    for (const auto& c : db::kSummaryColumns) k.push_back({c.name, nullptr, &c});
    std::sort(k.begin(), k.end(), [](const SummaryKey& a, const SummaryKey& b) { return a.name < b.name; });
    return k;
  }();
  return keys;
}

}  // namespace

json summary_document(const db::RunRecord& r) {
  json j = {{"id", r.id},
            {"status", db::to_string(r.status)},
            {"robot", r.robot},
            {"created_at", r.created_at},
            {"started_at", json_or_null(r.started_at)},
            {"finished_at", json_or_null(r.finished_at)},
            {"sweep_id", json_or_null(r.sweep_id)},
            {"tags", r.tags},
            {"note", r.note},
            {"request_hash", r.request_hash},
            {"version", r.version}};
  db::for_each_summary_column(
      r.summary, [&](const db::SummaryColumn& c, const auto& v) { j[std::string(c.name)] = json_or_null(v); });
  return j;
}

void write_summary(api::JsonWriter& w, const db::RunRecord& r) {
  w.begin_object();
  for (const SummaryKey& k : sorted_keys()) {
    w.key(k.name);
    if (k.write) k.write(w, r);
    else std::visit([&](auto member) { w.value(r.summary.*member); }, k.column->member);
  }
  w.end_object();
}

}  // namespace eelab::server
