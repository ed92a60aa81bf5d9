#include "sweep/progress_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace eelab::sweep {

std::string format_duration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 10) std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return buf;
}

namespace {
std::size_t todo(const Progress& p) { return p.total - p.skipped; }
}  // namespace

std::string progress_bar(const Progress& p, int width) {
  const std::size_t n = todo(p);
  const double frac = n ? static_cast<double>(p.done) / static_cast<double>(n) : 1.0;
  const int filled = std::clamp(static_cast<int>(std::floor(frac * width)), 0, width);
  std::string bar;
  bar.reserve(static_cast<std::size_t>(width) + 64);
  bar.push_back('[');
  bar.append(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  bar.push_back(']');
  char buf[160];
  std::snprintf(
      buf, sizeof buf, " %zu/%zu  %.1f runs/s  %s %s", p.done, n, p.runs_per_s, p.finished ? "took" : "ETA",
      p.finished ? format_duration(p.elapsed_s).c_str() : (p.eta_s ? format_duration(*p.eta_s).c_str() : "?"));
  bar += buf;
  if (p.failed) bar += "  (" + std::to_string(p.failed) + " failed)";
  return bar;
}

std::string progress_line(const Progress& p, const std::string& prefix) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %zu/%zu runs done (skipped %zu, failed %zu), %.1f runs/s, elapsed %s%s%s",
                prefix.c_str(), p.done, todo(p), p.skipped, p.failed, p.runs_per_s,
                format_duration(p.elapsed_s).c_str(), p.finished ? "" : ", ETA ",
                p.finished ? "" : (p.eta_s ? format_duration(*p.eta_s).c_str() : "?"));
  return buf;
}

}  // namespace eelab::sweep
