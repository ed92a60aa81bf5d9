#pragma once
// The bodies that can be large, made in pieces of about kPieceBytes (HttpResponse::chunks): every
// run a query matches, as CSV (summary columns, then each request parameter) or JSON Lines
// (summary, request and result per line); and one run's sample table as CSV or JSON. Each
// piece is made when the previous one is written, off the io threads, so memory holds one piece
// of the output, never the whole of it.

#include <memory>
#include <vector>

#include "db/store.hpp"
#include "server/http_message.hpp"

namespace eelab::server {

constexpr std::size_t kPieceBytes = 64 * 1024;

// CSV of every run `query` matches (with include_documents): summary columns, then the request
// parameters, the union over the runs in order of appearance. The store is read twice, a page
// at a time: once here for the header's columns, then as the body is sent.
BodyChunks runs_csv_body(const db::Store& store, db::RunQuery query);
// JSON Lines of every run `query` matches: `first` is its first page (read by the handler, so that
// a store error is still a problem answer); the next pages are read as the body is sent.
BodyChunks runs_jsonl_body(const db::Store& store, db::RunQuery query, db::RunPage first);

// A sample table: CSV with a header row, or {"columns": [...], "rows": [[...], ...]}; `every`
// keeps every N-th row and always the last one.
BodyChunks table_csv_body(std::shared_ptr<const db::SampleTable> table, std::size_t every);
BodyChunks table_json_body(std::shared_ptr<const db::SampleTable> table, std::size_t every);

}  // namespace eelab::server
