// The bodies made in pieces (server/run_export.hpp): put together, each equals the document built
// whole by nlohmann or by the whole-table CSV writer, and no piece is much over kPieceBytes.
#include "server/run_export.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "../db/db_test_util.hpp"
#include "api/run_result_json.hpp"

using eelab::server::BodyChunks;
using eelab::server::kPieceBytes;
using nlohmann::json;

namespace {

// Every piece of `body`, each checked against the size bound (at most one row over it).
std::vector<std::string> pieces(BodyChunks body, std::size_t row_bound) {
  std::vector<std::string> out;
  for (int i = 0; i < 100000; ++i) {
    std::string piece;
    const bool more = body(piece);
    EXPECT_LE(piece.size(), kPieceBytes + row_bound) << "piece " << i;
    out.push_back(std::move(piece));
    if (!more) return out;
  }
  ADD_FAILURE() << "the body did not end";
  return out;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += p;
  return s;
}

// rows × 11 columns of distinct values (integers, fractions, a negative and a tiny one).
std::shared_ptr<const eelab::db::SampleTable> table(std::size_t rows) {
  auto t = std::make_shared<eelab::db::SampleTable>();
  t->columns = eelab::api::sample_columns();
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < t->columns.size(); ++c)
      t->values.push_back(c == 0 ? static_cast<double>(r)
                                 : (r + 1.0) / (c + 3.0) - (c == 5 ? 1e3 : 0) + (c == 7 ? 1e-300 : 0));
  return t;
}

}  // namespace

TEST(RunExport, SampleJsonInPiecesEqualsTheWholeDocument) {
  for (std::size_t rows : {0u, 1u, 7u, 20000u}) {
    for (std::size_t every : {1u, 3u, 1000u}) {
      const auto t = table(rows);
      const auto parts = pieces(eelab::server::table_json_body(t, every), 400);
      if (rows == 20000 && every == 1) EXPECT_GT(parts.size(), 10u);  // ~5 MB: many pieces
      // The reference: the document as the handler built it whole before (every N-th row and the last).
      json expected_rows = json::array();
      const std::size_t nc = t->columns.size();
      for (std::size_t r = 0; r < rows; ++r)
        if (r % every == 0 || r + 1 == rows)
          expected_rows.push_back(std::vector<double>(t->values.begin() + r * nc, t->values.begin() + (r + 1) * nc));
      const json expected = {{"columns", t->columns}, {"rows", expected_rows}};
      EXPECT_EQ(joined(parts), expected.dump()) << rows << " rows, every " << every;
    }
  }
}

TEST(RunExport, SampleCsvInPiecesEqualsTheWholeTableWriter) {
  for (std::size_t rows : {0u, 1u, 20000u}) {
    for (std::size_t every : {1u, 7u}) {
      const auto t = table(rows);
      const auto parts = pieces(eelab::server::table_csv_body(t, every), 400);
      std::ostringstream whole;
      eelab::api::write_table_csv(whole, t->columns, t->values, every);
      EXPECT_EQ(joined(parts), whole.str()) << rows << " rows, every " << every;
      if (rows == 20000 && every == 1) EXPECT_GT(parts.size(), 10u);
    }
  }
}

TEST(RunExport, JsonLinesReadEveryPageOfTheStore) {
  eelab::db::test::TempDir dir;
  auto store = eelab::db::SqliteStore::open(dir.file("export.db"));
  // More runs than two pages of the store's largest page (kMaxListLimit).
  const std::size_t n = 2 * eelab::db::kMaxListLimit + 37;
  std::set<std::string> created;
  std::vector<std::future<eelab::db::RunRecord>> pending;
  for (std::size_t i = 0; i < n; ++i) {
    eelab::db::NewRun run;
    run.request_json = eelab::db::test::snake_request(3 + static_cast<std::int64_t>(i % 5)).dump();
    run.normalized_request_json = run.request_json;
    run.request_hash = "h" + std::to_string(i);
    run.version = "test";
    pending.push_back(store.submit_run(std::move(run)));
  }
  for (auto& f : pending) created.insert(f.get().id);
  eelab::db::RunQuery q;
  q.limit = eelab::db::kMaxListLimit;
  q.include_documents = true;
  auto first = store.list_runs(q);
  const auto parts = pieces(eelab::server::runs_jsonl_body(store, q, std::move(first)), 4096);
  std::istringstream lines(joined(parts));
  std::set<std::string> exported;
  std::size_t count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    const json doc = json::parse(line);
    exported.insert(doc.at("id").get<std::string>());
    EXPECT_EQ(doc.at("request").at("robot"), "snake");
  }
  EXPECT_EQ(count, n);
  EXPECT_EQ(exported, created);
}

TEST(RunExport, RunsCsvHasOneHeaderAndOneRowPerRunOverSeveralStorePages) {
  eelab::db::test::TempDir dir;
  auto store = eelab::db::SqliteStore::open(dir.file("export.db"));
  std::vector<std::future<eelab::db::RunRecord>> pending;
  for (int i = 0; i < 3000; ++i) {
    eelab::db::NewRun run;
    run.request_json =
        (i % 2 ? eelab::db::test::rov_request(100 + i) : eelab::db::test::snake_request(3 + i % 5)).dump();
    run.normalized_request_json = run.request_json;
    run.request_hash = "h" + std::to_string(i);
    run.version = "test";
    pending.push_back(store.submit_run(std::move(run)));
  }
  std::vector<eelab::db::RunRecord> runs;
  for (auto& f : pending) runs.push_back(f.get());
  eelab::db::RunQuery q;  // six pages of the store's largest page
  q.limit = eelab::db::kMaxListLimit;
  q.include_documents = true;
  const auto parts = pieces(eelab::server::runs_csv_body(store, q), 4096);
  EXPECT_GT(parts.size(), 1u);
  std::istringstream lines(joined(parts));
  std::string header;
  std::getline(lines, header);
  // Parameter columns of both robots, each once.
  EXPECT_NE(header.find(",request.snake.links"), std::string::npos);
  EXPECT_NE(header.find(",request.thrust.tau[0]"), std::string::npos);
  EXPECT_EQ(header.find(",request.snake.links"), header.rfind(",request.snake.links"));
  std::size_t rows = 0;
  for (std::string line; std::getline(lines, line);) rows += !line.empty();
  EXPECT_EQ(rows, runs.size());
}
