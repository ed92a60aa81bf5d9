#pragma once
// A run's summary as the API lists it (GET /api/v1/runs items, the JSONL export): its record's
// columns and the summary of its request and result, never the documents.
//   summary_document: the summary as a JSON value.
//   write_summary: the same object as text, straight into a page being written (no tree: a page
//   of 50 summaries is most of the cost of a list request otherwise). Both write the same bytes
//   (tests/server/run_summary_test.cpp checks it on random records).
#include <nlohmann/json.hpp>

#include "api/json_writer.hpp"
#include "db/records.hpp"

namespace eelab::server {

nlohmann::json summary_document(const db::RunRecord& record);
void write_summary(api::JsonWriter& out, const db::RunRecord& record);

}  // namespace eelab::server
