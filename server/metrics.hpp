#pragma once
// GET /metrics: the server's state in the Prometheus text exposition format (version 0.0.4),
// for a lab's Prometheus to scrape (deploy/prometheus/). Counters and histograms are updated
// where things happen (run ends, store writes, answered requests); gauges are read at the scrape.
//
//   eelab_runs_finished_total{status}     runs that ended since the start, by final status
//   eelab_runs_queued, eelab_runs_running, eelab_paced_sessions, eelab_stream_clients, eelab_workers
//   eelab_sweeps_active, eelab_sweep_points{sweep_id,state="done"|"failed"|"total"}
//   eelab_run_wall_seconds                 histogram: wall time of a run's simulation
//   eelab_run_simulated_seconds            histogram: simulated time of a run
//   eelab_store_write_seconds              histogram: a finished run's write to the store
//   eelab_http_responses_total{code}       answers by status class ("2xx", "4xx", ...)
//   eelab_list_pages_total{source}         run-list pages answered from the kept pages ("cache")
//                                          or read from the store ("store")

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace eelab::server {

// Fixed upper bounds (le), counts kept lock-free; observe() from any thread.
class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);
  void observe(double value);
  void write(std::string& out, const std::string& name, const std::string& help) const;

 private:
  std::vector<double> bounds_;
  std::vector<std::atomic<std::uint64_t>> counts_;  // one per bound, then +Inf
  std::atomic<std::uint64_t> micro_sum_{0};         // the sum in millionths (values >= 0)
};

struct ServerMetrics {
  ServerMetrics();
  std::array<std::atomic<std::uint64_t>, 5> finished{};   // completed, time_limit, diverged, cancelled, failed
  std::array<std::atomic<std::uint64_t>, 5> responses{};  // 1xx .. 5xx
  std::atomic<std::uint64_t> list_pages_cached{0}, list_pages_read{0};  // GET /api/v1/runs
  Histogram run_wall_seconds, run_simulated_seconds, store_write_seconds;

  void count_finished(const std::string& status);
  void count_response(int http_status);
};

struct SweepProgress {
  std::string id;
  std::int64_t done = 0, failed = 0, total = 0;
};
struct MetricsGauges {
  std::size_t queued = 0, running = 0, paced = 0, stream_clients = 0;
  int workers = 0;
  std::vector<SweepProgress> sweeps;  // the queued and running ones
  std::uint64_t store_events = 0;     // events the store delivered (server/run_watch.hpp)
  std::size_t watched_runs = 0;       // streams waiting on runs run elsewhere
};

std::string metrics_text(const ServerMetrics& metrics, const MetricsGauges& gauges);

}  // namespace eelab::server
