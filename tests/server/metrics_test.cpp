// The Prometheus text of server/metrics.hpp: cumulative histogram buckets, counters by label,
// label escaping. Expected values are worked out by hand from the observations below.
#include "server/metrics.hpp"

#include <gtest/gtest.h>

using eelab::server::Histogram;
using eelab::server::MetricsGauges;
using eelab::server::ServerMetrics;

namespace {
bool has_line(const std::string& text, const std::string& line) {
  std::string needle = "\n";
  needle += line;
  needle += '\n';
  return text.find(needle) != std::string::npos;
}
}  // namespace

TEST(Metrics, HistogramBucketsAreCumulativeWithSumAndCount) {
  Histogram h({0.001, 0.01, 1});
  for (double v : {0.0005, 0.001, 0.002, 0.5, 5.0, 1000.0}) h.observe(v);
  std::string out = "\n";
  h.write(out, "x_seconds", "help");
  // 0.0005 and 0.001 (le is inclusive) | 0.002 | 0.5 | 5 and 1000 above every bound.
  EXPECT_TRUE(has_line(out, "x_seconds_bucket{le=\"0.001\"} 2")) << out;
  EXPECT_TRUE(has_line(out, "x_seconds_bucket{le=\"0.01\"} 3")) << out;
  EXPECT_TRUE(has_line(out, "x_seconds_bucket{le=\"1\"} 4")) << out;
  EXPECT_TRUE(has_line(out, "x_seconds_bucket{le=\"+Inf\"} 6")) << out;
  EXPECT_TRUE(has_line(out, "x_seconds_count 6")) << out;
  // In millionths: 500 + 1000 + 2000 + 500 000 + 5 000 000 + 1 000 000 000 = 1 005 503 500.
  EXPECT_TRUE(has_line(out, "x_seconds_sum 1005.5035")) << out;
  EXPECT_NE(out.find("# TYPE x_seconds histogram\n"), std::string::npos);
}

TEST(Metrics, CountersByStatusAndClassAndTheSweepLabels) {
  ServerMetrics m;
  m.count_finished("completed");
  m.count_finished("completed");
  m.count_finished("cancelled");
  m.count_finished("no-such-status");  // not counted anywhere
  m.count_response(200);
  m.count_response(201);
  m.count_response(404);
  m.count_response(503);
  m.list_pages_cached = 7;
  m.list_pages_read = 3;
  MetricsGauges g;
  g.queued = 3;
  g.workers = 2;
  g.sweeps.push_back({"a\"b\\c", 4, 1, 10});
  std::string out = "\n";
  out += eelab::server::metrics_text(m, g);
  EXPECT_TRUE(has_line(out, "eelab_runs_finished_total{status=\"completed\"} 2")) << out;
  EXPECT_TRUE(has_line(out, "eelab_runs_finished_total{status=\"cancelled\"} 1"));
  EXPECT_TRUE(has_line(out, "eelab_runs_finished_total{status=\"failed\"} 0"));
  EXPECT_TRUE(has_line(out, "eelab_http_responses_total{code=\"2xx\"} 2"));
  EXPECT_TRUE(has_line(out, "eelab_http_responses_total{code=\"4xx\"} 1"));
  EXPECT_TRUE(has_line(out, "eelab_http_responses_total{code=\"5xx\"} 1"));
  EXPECT_TRUE(has_line(out, "eelab_list_pages_total{source=\"cache\"} 7"));
  EXPECT_TRUE(has_line(out, "eelab_list_pages_total{source=\"store\"} 3"));
  EXPECT_TRUE(has_line(out, "eelab_runs_queued 3"));
  EXPECT_TRUE(has_line(out, "eelab_workers 2"));
  EXPECT_TRUE(has_line(out, "eelab_sweeps_active 1"));
  EXPECT_TRUE(has_line(out, "eelab_sweep_points{sweep_id=\"a\\\"b\\\\c\",state=\"done\"} 4")) << out;
  EXPECT_TRUE(has_line(out, "eelab_sweep_points{sweep_id=\"a\\\"b\\\\c\",state=\"total\"} 10"));
}
