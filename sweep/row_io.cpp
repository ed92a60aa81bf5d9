#include "sweep/row_io.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "api/input_file.hpp"
#include "api/json_text.hpp"

namespace eelab::sweep {

using nlohmann::json;

OutputFormat parse_output_format(const std::string& name) {
  if (name == "csv") return OutputFormat::csv;
  if (name == "jsonl" || name == "ndjson") return OutputFormat::jsonl;
  sweep_error("format", name, "csv | jsonl");
}

OutputFormat format_for_path(const std::string& path) {
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".jsonl") || ends(".ndjson") || ends(".json") ? OutputFormat::jsonl : OutputFormat::csv;
}

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> cols = {"status",         "message",
                                                "time_s",         "distance_m",
                                                "energy_j",       "cot",
                                                "mean_power_w",   "mean_speed_m_s",
                                                "max_speed_m_s",  "max_forward_speed_m_s",
                                                "cycle_power_w",  "energy_balance_residual",
                                                "steps",          "rhs_evals",
                                                "jacobian_evals", "failed_steps",
                                                "wall_time_s",    "request_hash"};
  return cols;
}

std::vector<std::string> label_names(const Columns& columns) {
  std::vector<std::string> names;
  names.reserve(columns.size());
  for (const auto& c : columns) names.push_back(c.first);
  return names;
}

std::vector<std::string> csv_header(const std::vector<std::string>& labels) {
  std::vector<std::string> h{"index"};
  h.insert(h.end(), labels.begin(), labels.end());
  const auto& r = result_columns();
  h.insert(h.end(), r.begin(), r.end());
  return h;
}

std::string number_text(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : json(v).dump();
}

namespace {

// The result values in result_columns() order (after status and message, before request_hash);
// null where there is no value.
std::vector<json> result_values(const Row& row) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  auto opt = [&](const std::optional<double>& v) { return v ? num(*v) : json(nullptr); };
  if (!row.result) return std::vector<json>(14, json(nullptr));
  const RunResult& r = *row.result;
  std::vector<json> v = {num(r.time_s),
                         num(r.distance_m),
                         num(r.energy_j),
                         opt(r.cot),
                         num(r.mean_power_w),
                         num(r.mean_speed_m_s),
                         num(r.max_speed_m_s),
                         num(r.max_forward_speed_m_s),
                         opt(r.cycle_power_w),
                         num(r.audit.residual),
                         json(r.stats.steps),
                         json(r.stats.rhs_evals),
                         json(r.stats.jacobian_evals),
                         json(r.stats.failed_steps)};
  return v;
}

std::string value_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return number_text(v.get<double>());
  return cell_text(v);
}

}  // namespace

std::vector<std::string> row_cells(const Row& row) {
  std::vector<std::string> cells;
  cells.reserve(1 + row.columns.size() + result_columns().size());
  cells.push_back(std::to_string(row.index));
  for (const auto& c : row.columns) cells.push_back(value_cell(c.second));
  cells.push_back(row.status);
  cells.push_back(row.message);
  for (const json& v : result_values(row)) cells.push_back(value_cell(v));
  cells.push_back(number_text(row.wall_time_s));
  cells.push_back(row.hash);
  return cells;
}

json row_json(const Row& row) {
  json j;
  j["index"] = row.index;
  json axes = json::object();
  for (const auto& c : row.columns) axes[c.first] = c.second;
  j["axes"] = axes;
  j["status"] = row.status;
  j["message"] = row.message;
  const auto values = result_values(row);
  const auto& cols = result_columns();
  for (std::size_t i = 0; i < values.size(); ++i) j[cols[2 + i]] = values[i];
  j["wall_time_s"] = row.wall_time_s;
  j["request_hash"] = row.hash;
  return j;
}

namespace {

class CsvWriter : public RowWriter {
 public:
  CsvWriter(std::ostream& out, const std::vector<std::string>& labels, bool header) : out_(out) {
    if (header) {
      out_ << csv_record(csv_header(labels));
      out_.flush();
    }
  }
  void write(const Row& row) override {
    out_ << csv_record(row_cells(row));
    out_.flush();
    if (!out_) throw std::runtime_error("cannot write the output (disk full?)");
  }

 private:
  std::ostream& out_;
};

class JsonlWriter : public RowWriter {
 public:
  explicit JsonlWriter(std::ostream& out) : out_(out) {}
  void write(const Row& row) override {
    out_ << api::dump_json_text(row_json(row)) << '\n';
    out_.flush();
    if (!out_) throw std::runtime_error("cannot write the output (disk full?)");
  }

 private:
  std::ostream& out_;
};

}  // namespace

std::unique_ptr<RowWriter> make_row_writer(std::ostream& out, OutputFormat format,
                                           const std::vector<std::string>& labels, bool header) {
  if (format == OutputFormat::csv) return std::make_unique<CsvWriter>(out, labels, header);
  return std::make_unique<JsonlWriter>(out);
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text, std::size_t* complete_bytes) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string cell;
  bool in_quotes = false, cell_quoted = false;
  std::size_t complete = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"' && cell.empty() && !cell_quoted) {
      in_quotes = cell_quoted = true;
    } else if (c == ',') {
      record.push_back(std::move(cell));
      cell.clear();
      cell_quoted = false;
    } else if (c == '\n') {
      if (!cell.empty() && cell.back() == '\r' && !cell_quoted) cell.pop_back();
      record.push_back(std::move(cell));
      cell.clear();
      cell_quoted = false;
      records.push_back(std::move(record));
      record.clear();
      complete = i + 1;
    } else {
      cell += c;
    }
  }
  if (complete_bytes) *complete_bytes = complete;
  return records;  // a record without its final newline is not complete and is left out
}

ExistingRows read_existing_rows(const std::string& path, OutputFormat format) {
  // Only a regular file holds rows to resume from: none is a new output, a device (/dev/null) or
  // a pipe is written without looking, a directory cannot be written at all.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) sweep_error("out", path, "a file to write the rows to, not a directory");
  if (!std::filesystem::is_regular_file(status)) return {};
  const api::InputFile in = api::read_input_file(path, std::numeric_limits<std::size_t>::max());
  if (!in.ok()) sweep_error("out", path, "a file that can be read to resume from it (" + in.error + ")");
  return parse_existing_rows(in.text, format, path);
}

ExistingRows parse_existing_rows(const std::string& text, OutputFormat format, const std::string& path) {
  ExistingRows ex;
  ex.exists = true;
  if (format == OutputFormat::csv) {
    std::size_t complete = 0;
    auto records = parse_csv(text, &complete);
    ex.complete_bytes = complete;
    ex.torn_tail = complete < text.size();
    if (records.empty()) return ex;
    ex.header = records.front();
    std::size_t hash_col = ex.header.size(), status_col = ex.header.size();
    for (std::size_t i = 0; i < ex.header.size(); ++i) {
      if (ex.header[i] == "request_hash") hash_col = i;
      if (ex.header[i] == "status") status_col = i;
    }
    if (hash_col == ex.header.size() || status_col == ex.header.size())
      sweep_error("out", path,
                  "the existing file has no request_hash/status columns: not a sweep output "
                  "(use another --out, or --overwrite)");
    for (std::size_t r = 1; r < records.size(); ++r) {
      const auto& rec = records[r];
      if (rec.size() != ex.header.size())
        sweep_error("out", path,
                    "line " + std::to_string(r + 1) + " has " + std::to_string(rec.size()) + " cells, the header " +
                        std::to_string(ex.header.size()) + " (use another --out, or --overwrite)");
      ++ex.rows;
      if (rec[status_col] != "cancelled") ex.done.insert(rec[hash_col]);
    }
    return ex;
  }
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      ex.torn_tail = true;  // a partial last line: the run was killed while writing it
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ex.complete_bytes = pos;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    api::JsonText parsed = api::parse_json_text(line);  // the depth limit; no exception
    if (!parsed.ok())
      sweep_error("out", path, "line " + std::to_string(line_no) + " is not JSON (use another --out, or --overwrite)");
    const json& j = parsed.value;
    if (!j.is_object() || !j.contains("request_hash") || !j["request_hash"].is_string())
      sweep_error("out", path, "line " + std::to_string(line_no) + " has no request_hash: not a sweep output");
    if (j.contains("status") && !j["status"].is_string())
      sweep_error("out", path,
                  "line " + std::to_string(line_no) + " has a status that is not text: not a sweep output");
    ++ex.rows;
    if (j.value("status", "") != "cancelled") ex.done.insert(j["request_hash"].get<std::string>());
  }
  return ex;
}

}  // namespace eelab::sweep
