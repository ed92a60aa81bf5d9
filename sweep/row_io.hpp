#pragma once
// Result rows as CSV or JSON Lines, one row per run, written as the runs finish; and reading
// back a partly written output to resume a sweep.
//
// Columns: index, the point's labels (axis values), then status, message, time_s, distance_m,
// energy_j, cot, mean_power_w, mean_speed_m_s, max_speed_m_s, max_forward_speed_m_s,
// cycle_power_w, energy_balance_residual, steps, rhs_evals, jacobian_evals, failed_steps, wall_time_s, request_hash.
// Numbers are written in the shortest form that reads back to the same double; a value that
// does not exist (COT of a run that did not move, anything of a run that never ran) is empty
// in CSV and null in JSON Lines. JSON Lines puts the labels under "axes".

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <unordered_set>
#include <vector>

#include "api/csv.hpp"
#include "sweep/engine.hpp"

namespace eelab::sweep {

enum class OutputFormat { csv, jsonl };
// "csv" | "jsonl" (also "ndjson"); throws ProblemError otherwise.
OutputFormat parse_output_format(const std::string& name);
// From a file name: .jsonl / .ndjson / .json → jsonl, anything else csv.
OutputFormat format_for_path(const std::string& path);

const std::vector<std::string>& result_columns();  // the columns after the labels
std::vector<std::string> csv_header(const std::vector<std::string>& labels);
std::vector<std::string> label_names(const Columns& columns);

// The row's cells in csv_header order (labels first, in the row's own order).
std::vector<std::string> row_cells(const Row& row);
nlohmann::json row_json(const Row& row);
// One CSV record: api::csv_record (api/csv.hpp), cells quoted when they hold a comma, quote,
// CR/LF or edge spaces.
using api::csv_record;
// Shortest round-trip text of a double.
std::string number_text(double v);

class RowWriter {
 public:
  virtual ~RowWriter() = default;
  virtual void write(const Row& row) = 0;  // writes and flushes one row
};
// Writes the header first when `header` is true.
std::unique_ptr<RowWriter> make_row_writer(std::ostream& out, OutputFormat format,
                                           const std::vector<std::string>& labels, bool header);

// What an existing output file already holds.
struct ExistingRows {
  bool exists = false;
  std::vector<std::string> header;       // CSV only; empty for an empty file
  std::unordered_set<std::string> done;  // request hashes of finished rows (not "cancelled")
  std::size_t rows = 0;                  // complete rows read
  std::uintmax_t complete_bytes = 0;     // length up to the last complete line
  bool torn_tail = false;                // the file ends in a partial line (cut off when resuming)
};
// Throws ProblemError when the file cannot be read as a sweep output of this format
// (no request_hash column, a malformed line that is not the last one, ...).
ExistingRows read_existing_rows(const std::string& path, OutputFormat format);
// The same for the file's text (`path` only names it in the problem; tests/fuzz/documents_fuzz).
ExistingRows parse_existing_rows(const std::string& text, OutputFormat format, const std::string& path);
// Parse CSV text into records (RFC 4180 quoting; a record may span lines inside quotes).
// `complete_bytes` receives the length up to the end of the last complete record.
std::vector<std::vector<std::string>> parse_csv(const std::string& text, std::size_t* complete_bytes = nullptr);

}  // namespace eelab::sweep
