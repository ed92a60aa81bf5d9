// CSV/JSON Lines rows: quoting, round trips, the column layout, reading partly written files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sweep/row_io.hpp"

using namespace eelab::sweep;
using nlohmann::json;

namespace {
Row sample_row(bool with_result) {
  Row r;
  r.index = 7;
  r.columns = {{"links", 10}, {"gait.pattern", "eel"}, {"thrust.tau", json::parse("[1,0,0,0,0,0]")}};
  r.hash = "0123456789abcdef";
  r.status = with_result ? "completed" : "error";
  r.message = with_result ? "distance reached" : "boom, \"quoted\"";
  r.wall_time_s = 0.25;
  if (with_result) {
    eelab::RunResult res;
    res.time_s = 7.5;
    res.energy_j = 20.837360071331815;
    res.cot = 0.0804946865668708;
    res.stats.steps = 1289;
    r.result = res;
  }
  return r;
}
std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("eelab_rowio_" + std::to_string(::getpid()) + "_" + name)).string();
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
}  // namespace

TEST(RowIo, CsvQuotingAndRoundTrip) {
  const std::vector<std::string> cells{"a", "b,c", "say \"hi\"", " x", "", "two\nlines"};
  const std::string rec = csv_record(cells);
  EXPECT_EQ(rec, "a,\"b,c\",\"say \"\"hi\"\"\",\" x\",,\"two\nlines\"\n");
  std::size_t complete = 0;
  const auto parsed = parse_csv(rec + rec, &complete);
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_EQ(parsed[0], cells);
  EXPECT_EQ(complete, 2 * rec.size());
}

TEST(RowIo, TornLastRecordIsNotComplete) {
  std::size_t complete = 0;
  const auto parsed = parse_csv("h1,h2\n1,2\n3,", &complete);
  EXPECT_EQ(parsed.size(), 2u);
  EXPECT_EQ(complete, 10u);
}

TEST(RowIo, NumbersRoundTrip) {
  for (double v : {0.1, 5634.888833443828, 1e-300, -2.5e17, 3.0}) EXPECT_EQ(std::stod(number_text(v)), v) << v;
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(3.0), "3");
}

TEST(RowIo, CellsFollowTheHeader) {
  const std::vector<std::string> labels{"links", "gait.pattern", "thrust.tau"};
  const auto header = csv_header(labels);
  EXPECT_EQ(header.front(), "index");
  EXPECT_EQ(header[1], "links");
  EXPECT_EQ(header.back(), "request_hash");
  for (bool with : {true, false}) {
    const auto cells = row_cells(sample_row(with));
    ASSERT_EQ(cells.size(), header.size());
    auto at = [&](const std::string& col) {
      return cells[std::find(header.begin(), header.end(), col) - header.begin()];
    };
    EXPECT_EQ(at("index"), "7");
    EXPECT_EQ(at("links"), "10");
    EXPECT_EQ(at("gait.pattern"), "eel");
    EXPECT_EQ(at("thrust.tau"), "[1,0,0,0,0,0]");
    EXPECT_EQ(at("request_hash"), "0123456789abcdef");
    if (with) {
      EXPECT_EQ(std::stod(at("energy_j")), 20.837360071331815);
      EXPECT_EQ(at("steps"), "1289");
      EXPECT_EQ(at("status"), "completed");
    } else {
      EXPECT_EQ(at("energy_j"), "");  // a run that never ran has no numbers
      EXPECT_EQ(at("cot"), "");
      EXPECT_EQ(at("status"), "error");
    }
  }
  // A CSV record of the row parses back to the same cells.
  const auto back = parse_csv(csv_record(row_cells(sample_row(false))));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0], row_cells(sample_row(false)));
}

TEST(RowIo, JsonRow) {
  const json j = row_json(sample_row(true));
  EXPECT_EQ(j["axes"]["links"], 10);
  EXPECT_EQ(j["axes"]["thrust.tau"], json::parse("[1,0,0,0,0,0]"));
  EXPECT_EQ(j["energy_j"], 20.837360071331815);
  EXPECT_EQ(j["request_hash"], "0123456789abcdef");
  EXPECT_TRUE(row_json(sample_row(false))["energy_j"].is_null());
  for (const auto& col : result_columns()) EXPECT_TRUE(j.contains(col)) << col;
}

TEST(RowIo, FormatFromPath) {
  EXPECT_EQ(format_for_path("out.jsonl"), OutputFormat::jsonl);
  EXPECT_EQ(format_for_path("out.ndjson"), OutputFormat::jsonl);
  EXPECT_EQ(format_for_path("out.csv"), OutputFormat::csv);
  EXPECT_EQ(format_for_path("out"), OutputFormat::csv);
  EXPECT_THROW(parse_output_format("xml"), eelab::api::ProblemError);
}

TEST(RowIo, ReadExistingCsv) {
  const std::string path = temp_file("a.csv");
  const std::vector<std::string> labels{"links", "gait.pattern", "thrust.tau"};
  std::string text = csv_record(csv_header(labels)) + csv_record(row_cells(sample_row(true)));
  Row cancelled = sample_row(true);
  cancelled.status = "cancelled";
  cancelled.hash = "ffffffffffffffff";
  text += csv_record(row_cells(cancelled));
  write_text(path, text + "8,5,lat");  // a torn last line
  const auto ex = read_existing_rows(path, OutputFormat::csv);
  EXPECT_TRUE(ex.exists);
  EXPECT_EQ(ex.rows, 2u);
  EXPECT_TRUE(ex.torn_tail);
  EXPECT_EQ(ex.complete_bytes, text.size());
  EXPECT_EQ(ex.done.size(), 1u);  // the cancelled row is not done
  EXPECT_TRUE(ex.done.count("0123456789abcdef"));
  EXPECT_EQ(ex.header, csv_header(labels));
  // A file that is not a sweep output is refused.
  write_text(path, "a,b\n1,2\n");
  EXPECT_THROW(read_existing_rows(path, OutputFormat::csv), eelab::api::ProblemError);
  std::filesystem::remove(path);
  EXPECT_FALSE(read_existing_rows(path, OutputFormat::csv).exists);
}

TEST(RowIo, ReadExistingJsonl) {
  const std::string path = temp_file("a.jsonl");
  const std::string line = row_json(sample_row(true)).dump() + "\n";
  write_text(path, line + "\n" + line + "{\"index\": 3, \"requ");
  auto ex = read_existing_rows(path, OutputFormat::jsonl);
  EXPECT_EQ(ex.rows, 2u);
  EXPECT_TRUE(ex.torn_tail);
  EXPECT_EQ(ex.complete_bytes, 2 * line.size() + 1);
  EXPECT_EQ(ex.done.size(), 1u);
  write_text(path, line + "not json\n" + line);
  EXPECT_THROW(read_existing_rows(path, OutputFormat::jsonl), eelab::api::ProblemError);
  std::filesystem::remove(path);
}

// Lines a sweep never writes are refused as problems, not exceptions of another kind (a status
// that is not text threw json::type_error through `eelab sweep` and aborted it; documents_fuzz's
// reproducer jsonl_status_not_text), and nesting past the JSON depth limit is "not JSON".
TEST(RowIo, ExistingJsonlLinesOfTheWrongShapeAreProblems) {
  for (const std::string& text : {std::string("{\"request_hash\": \"x\", \"status\": 5}\n"),
                                  std::string("{\"request_hash\": 7}\n"), std::string(200, '[') + "\n"}) {
    SCOPED_TRACE(text.substr(0, 60));
    EXPECT_THROW(parse_existing_rows(text, OutputFormat::jsonl, "rows.jsonl"), eelab::api::ProblemError);
  }
  const auto ex = parse_existing_rows("{\"request_hash\": \"x\"}\n", OutputFormat::jsonl, "rows.jsonl");
  EXPECT_EQ(ex.rows, 1u);  // no status: finished (an older output), as before
  EXPECT_EQ(ex.done.count("x"), 1u);
}
