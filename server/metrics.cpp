#include "server/metrics.hpp"

#include <cmath>
#include <cstdio>

namespace eelab::server {

namespace {

constexpr std::array<const char*, 5> kStatuses = {"completed", "time_limit", "diverged", "cancelled", "failed"};

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void header(std::string& out, const std::string& name, const char* type, const std::string& help) {
  out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
}

void gauge(std::string& out, const std::string& name, const std::string& help, double v) {
  header(out, name, "gauge", help);
  out += name + " " + number(v) + "\n";
}

// A label value with \, " and newline escaped (sweep ids are plain, but the rule is general).
std::string label(const std::string& v) {
  std::string s;
  for (char c : v) {
    if (c == '\\' || c == '"') s += '\\';
    if (c == '\n') {
      s += "\\n";
      continue;
    }
    s += c;
  }
  return s;
}

}  // namespace

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(bounds_.size() + 1) {}

void Histogram::observe(double v) {
  if (!(v >= 0)) v = 0;  // NaN and negatives count as 0 (durations and times are >= 0)
  std::size_t i = 0;
  while (i < bounds_.size() && v > bounds_[i]) ++i;
  counts_[i].fetch_add(1, std::memory_order_relaxed);
  micro_sum_.fetch_add(static_cast<std::uint64_t>(std::llround(v * 1e6)), std::memory_order_relaxed);
}

void Histogram::write(std::string& out, const std::string& name, const std::string& help) const {
  header(out, name, "histogram", help);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i <= bounds_.size(); ++i) {
    cumulative += counts_[i].load(std::memory_order_relaxed);
    const std::string le = i < bounds_.size() ? number(bounds_[i]) : "+Inf";
    out += name + "_bucket{le=\"" + le + "\"} " + std::to_string(cumulative) + "\n";
  }
  out += name + "_sum " + number(static_cast<double>(micro_sum_.load(std::memory_order_relaxed)) / 1e6) + "\n";
  out += name + "_count " + std::to_string(cumulative) + "\n";
}

ServerMetrics::ServerMetrics()
    : run_wall_seconds({0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100, 300}),
      run_simulated_seconds({0.1, 0.3, 1, 3, 10, 30, 100, 300, 1000, 3000}),
      store_write_seconds({0.0001, 0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10}) {}

void ServerMetrics::count_finished(const std::string& status) {
  for (std::size_t i = 0; i < kStatuses.size(); ++i)
    if (status == kStatuses[i]) finished[i].fetch_add(1, std::memory_order_relaxed);
}

void ServerMetrics::count_response(int http_status) {
  const int cls = http_status / 100;
  if (cls >= 1 && cls <= 5) responses[static_cast<std::size_t>(cls - 1)].fetch_add(1, std::memory_order_relaxed);
}

std::string metrics_text(const ServerMetrics& m, const MetricsGauges& g) {
  std::string out;
  header(out, "eelab_runs_finished_total", "counter", "Runs that ended since the server started, by final status.");
  for (std::size_t i = 0; i < kStatuses.size(); ++i)
    out += std::string("eelab_runs_finished_total{status=\"") + kStatuses[i] + "\"} " +
           std::to_string(m.finished[i].load(std::memory_order_relaxed)) + "\n";
  gauge(out, "eelab_runs_queued", "Runs waiting for a worker.", static_cast<double>(g.queued));
  gauge(out, "eelab_runs_running", "Runs being simulated now.", static_cast<double>(g.running));
  gauge(out, "eelab_paced_sessions", "Live (paced) sessions now.", static_cast<double>(g.paced));
  gauge(out, "eelab_stream_clients", "Open WebSocket stream connections.", static_cast<double>(g.stream_clients));
  gauge(out, "eelab_workers", "The CPU budget (--workers) shared by runs and sweeps.", g.workers);
  header(out, "eelab_store_events_total", "counter",
         "Store events heard: run and sweep changes of this process and, on PostgreSQL, of every process "
         "(LISTEN/NOTIFY).");
  out += "eelab_store_events_total " + std::to_string(g.store_events) + "\n";
  gauge(out, "eelab_streams_waiting", "Streams waiting on runs that other processes run (workers).",
        static_cast<double>(g.watched_runs));
  gauge(out, "eelab_sweeps_active", "Sweeps queued or running.", static_cast<double>(g.sweeps.size()));
  header(out, "eelab_sweep_points", "gauge", "Points of each active sweep: done, failed and in all.");
  for (const auto& s : g.sweeps)
    for (const auto& [state, v] :
         {std::pair{"done", s.done}, std::pair{"failed", s.failed}, std::pair{"total", s.total}})
      out += "eelab_sweep_points{sweep_id=\"" + label(s.id) + "\",state=\"" + state + "\"} " + std::to_string(v) + "\n";
  m.run_wall_seconds.write(out, "eelab_run_wall_seconds", "Wall time of a run's simulation (s).");
  m.run_simulated_seconds.write(out, "eelab_run_simulated_seconds", "Simulated time of a run (s).");
  m.store_write_seconds.write(out, "eelab_store_write_seconds", "Writing a finished run to the store (s).");
  header(out, "eelab_http_responses_total", "counter", "HTTP answers since the server started, by status class.");
  for (std::size_t i = 0; i < m.responses.size(); ++i)
    out += "eelab_http_responses_total{code=\"" + std::to_string(i + 1) + "xx\"} " +
           std::to_string(m.responses[i].load(std::memory_order_relaxed)) + "\n";
  header(out, "eelab_list_pages_total", "counter",
         "Run-list pages answered from the kept pages or read from the store.");
  out += "eelab_list_pages_total{source=\"cache\"} " +
         std::to_string(m.list_pages_cached.load(std::memory_order_relaxed)) + "\n";
  out += "eelab_list_pages_total{source=\"store\"} " +
         std::to_string(m.list_pages_read.load(std::memory_order_relaxed)) + "\n";
  return out;
}

}  // namespace eelab::server
