#pragma once
// The sweep engine: runs grid points in parallel on a pool of worker threads, each run
// independent, and hands every finished run to a row callback as it finishes. A run that fails
// (diverged, an exception, an invalid request) is a row with its status and message, never the
// end of the sweep. Cancellation (an atomic flag the caller owns) stops taking new points and
// interrupts the runs in flight; interrupted runs give no row, so every row is a finished run and
// a resumed sweep redoes exactly the interrupted ones.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "sim/run_result.hpp"
#include "sim/simulate.hpp"
#include "sweep/grid.hpp"

namespace eelab::sweep {

// Row statuses: the RunStatus names (completed, time_limit, diverged) plus "invalid" (the
// request did not validate) and "error" (the run threw).
struct Row {
  std::size_t index = 0;
  Columns columns;
  std::string hash;
  std::string status;
  std::string message;
  std::optional<RunResult> result;  // absent for invalid and error rows
  double wall_time_s = 0;
};

bool row_failed(const std::string& status);  // diverged, invalid, error

struct Progress {
  std::size_t total = 0;    // points in the grid
  std::size_t skipped = 0;  // already done (resume)
  std::size_t done = 0;     // rows produced in this sweep
  std::size_t failed = 0;   // of which diverged, invalid or error
  std::size_t running = 0;  // runs in flight
  double elapsed_s = 0;
  double runs_per_s = 0;        // done / elapsed
  std::optional<double> eta_s;  // remaining / rate, once a run has finished
  bool finished = false;        // the last report of the sweep
};

using Runner = std::function<RunResult(const RunSpec&, const RunHooks&)>;

struct SweepOptions {
  unsigned jobs = 0;  // worker threads; 0 = std::thread::hardware_concurrency()
  const std::atomic<bool>* cancel = nullptr;
  // Called for every finished run, one call at a time (never concurrently), from a worker.
  std::function<void(const Row&)> on_row;
  // Called from the calling thread every progress_interval_s and once at the end.
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s = 0.5;
  // Points whose hash is here are skipped (the rows a resumed sweep already has).
  std::unordered_set<std::string> skip_hashes;
  Runner runner;  // default: eelab::simulate
};

struct SweepSummary {
  std::size_t total = 0, skipped = 0, done = 0, failed = 0;
  std::size_t interrupted = 0;  // runs cancelled in flight (no row)
  std::size_t not_started = 0;  // points never started because of cancellation
  bool cancelled = false;
  unsigned jobs = 0;
  double wall_time_s = 0;
};

// Runs the points (invalid points become "invalid" rows; call require_valid first to fail
// fast instead). Returns when every point has a row or the sweep was cancelled. An exception
// thrown by on_row stops the sweep and is rethrown here after the workers have stopped.
SweepSummary run_sweep(const std::vector<Point>& points, const SweepOptions& options);

// One point, on the calling thread (what a worker does).
Row run_point(const Point& point, const Runner& runner, const std::atomic<bool>* cancel);

// The order in which the workers of run_sweep take the points when there are two or more: the
// largest models (state size) first, in grid order within a size, invalid points last.
void start_larger_models_first(std::vector<const Point*>& todo);

}  // namespace eelab::sweep
