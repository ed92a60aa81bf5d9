#pragma once
// Plain values exchanged with the run store: what a caller writes (NewRun, FinishRun, RunPatch,
// NewSweep, SweepUpdate) and what it reads back (RunRecord, SweepRecord, SampleTable).
// Timestamps go in as std::chrono::system_clock::time_point and come out as ISO 8601 UTC text
// with milliseconds ("2024-05-01T12:34:56.789Z"), the form the database stores.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace eelab::db {

using Timestamp = std::chrono::system_clock::time_point;

// "YYYY-MM-DDTHH:MM:SS.mmmZ" (truncated to the millisecond).
std::string format_utc(Timestamp t);
// Accepts "YYYY-MM-DD", "YYYY-MM-DDTHH:MM[:SS[.fraction]]" followed by "Z" or "±HH:MM"
// (a date-time without a zone is rejected). nullopt when the text is not such a time.
std::optional<Timestamp> parse_utc(const std::string& text);

enum class RunState { queued, running, completed, time_limit, diverged, cancelled, failed };
const char* to_string(RunState state);
std::optional<RunState> parse_run_state(const std::string& text);
bool is_terminal(RunState state);  // everything but queued and running

enum class SweepState { queued, running, completed, cancelled, failed };
const char* to_string(SweepState state);
std::optional<SweepState> parse_sweep_state(const std::string& text);

// The filterable and sortable columns of a run, taken from its documents by summarize_request()
// and summarize_result() (db/summary.hpp). Absent values are NULL in the database: the snake's
// gait fields for an ROV run, tau_x_n for a snake run, every result field before the run ends,
// cot when the distance is zero.
struct RunSummary {
  // From the normalized request.
  std::optional<std::int64_t> links;
  std::optional<std::string> pattern;
  std::optional<double> alpha_deg, omega_deg_s, delta_deg, gamma_deg;
  std::optional<double> tau_x_n;
  std::optional<std::string> solver_method;
  std::optional<double> rtol;
  // From the result.
  std::optional<double> distance_m, time_s, energy_j, cot, mean_power_w, mean_speed_m_s, energy_balance_residual;
};

// Live progress of a running run. Kept in memory only (never written to the database) and
// dropped when the run finishes or is deleted.
struct RunProgress {
  double sim_time_s = 0, distance_m = 0, energy_j = 0;
  double fraction = 0;  // 0..1, the caller's estimate
};

// A time series: `columns` names, `values` row-major (values.size() == rows() * columns.size()).
// Stored bit-exactly (every double, including NaN payloads and -0.0, reads back identical).
struct SampleTable {
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  bool operator==(const SampleTable&) const = default;  // note: NaN != NaN
};

struct NewRun {
  std::string request_json;             // the request as the client sent it, stored verbatim
  std::string normalized_request_json;  // every default filled in; the summary comes from it
  std::string request_hash;
  std::string version;  // the server's version, e.g. "0.1.0+082d825f0011"
  std::optional<std::string> idempotency_key;
  std::optional<std::string> sweep_id;  // must name an existing sweep
  std::vector<std::string> tags;        // <= 32 tags, each 1..64 characters, no control chars
  std::string note;                     // <= 10 000 bytes
  std::optional<Timestamp> created_at;  // default: now
  // For the shared queue (db/job_queue.hpp): the run waits there until an `eelab worker`
  // claims it, instead of running in the process that created it. PostgreSQL only.
  bool for_workers = false;
};

struct FinishRun {
  RunState status = RunState::completed;  // must be terminal
  std::string result_json;                // the result document ("" for a run without one)
  std::string message;                    // "" -> the result's "message", if any
  std::optional<Timestamp> finished_at;   // default: now
  std::optional<SampleTable> samples;     // stored with the result, in the same transaction
};

// Only the fields that are set change.
struct RunPatch {
  std::optional<std::vector<std::string>> tags;
  std::optional<std::string> note;
};

struct RunRecord {
  std::string id;
  std::string robot;  // a robot type's name (the registry's: "snake", "rov", ...)
  RunState status = RunState::queued;
  std::string created_at;
  std::optional<std::string> started_at, finished_at;
  std::string version;
  std::string request_hash;
  std::optional<std::string> idempotency_key;
  std::optional<std::string> sweep_id;
  std::vector<std::string> tags;
  std::string note;
  std::string message;
  RunSummary summary;
  std::int64_t sample_rows = 0;  // rows of the stored time series (0: none); get_run() only, 0 in list pages
  // The documents: always filled by get_run(), by list_runs() only when asked.
  std::string request_json;
  std::string normalized_request_json;
  std::optional<std::string> result_json;  // byte-identical to what finish_run() was given
  std::optional<RunProgress> progress;     // only while running and reported
};

struct NewSweep {
  std::string spec_json;  // stored verbatim; must be valid JSON
  std::int64_t total = 0;
  SweepState status = SweepState::queued;
  std::optional<Timestamp> created_at;  // default: now
};

// Only the fields that are set change; the *_add fields are added atomically to the counts.
struct SweepUpdate {
  std::optional<SweepState> status;
  std::optional<std::int64_t> done, failed;
  std::int64_t done_add = 0, failed_add = 0;
  std::optional<std::string> message;  // why it failed or stopped
};

struct SweepRecord {
  std::string id;
  std::string created_at, updated_at;
  SweepState status = SweepState::queued;
  std::string spec_json;
  std::int64_t total = 0, done = 0, failed = 0;
  std::string message;
};

}  // namespace eelab::db
