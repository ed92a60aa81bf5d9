// The number and text formats of the paper report (sweep/paper_report_parts.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "sweep/paper_report_parts.hpp"

namespace eelab::sweep::paper::report {

// Significant-digit format without the "e+05" noise: 2.2574e5, 0.0451, 5634.9.
std::string num(double v, int sig) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e6 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
    std::string s = buf;
    const auto e = s.find('e');
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    if (mant.find('.') != std::string::npos) {
      while (mant.back() == '0') mant.pop_back();
      if (mant.back() == '.') mant.pop_back();
    }
    const int exp = std::stoi(ex);
    return mant + "e" + std::to_string(exp);
  }
  std::snprintf(buf, sizeof buf, "%.*g", sig, v);
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) s = s.substr(0, e) + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  return s;
}
std::string pct(double rel) {
  if (!std::isfinite(rel)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * rel);
  return buf;
}
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string verdict(bool pass) { return pass ? "**PASS**" : "**FAIL**"; }
double rel(double ours, double paper) { return paper != 0 ? (ours - paper) / paper : kNaN; }

std::string gait_text(const Run& r) {
  return "α " + num(r.info->alpha_deg, 4) + "°, ω " + num(r.info->omega_deg_s, 4) + "°/s, δ " +
         num(r.info->delta_deg, 4) + "°";
}

std::string range_text(const nlohmann::json& range) {
  std::string s = num(range.value("from", kNaN), 6) + " to " + num(range.value("to", kNaN), 6);
  if (range.contains("step")) s += " step " + num(range["step"].get<double>(), 6);
  if (range.contains("count")) s += ", " + std::to_string(range["count"].get<long long>()) + " values";
  return s;
}

std::string solver_text(const Outcome& o) {
  std::set<std::string> seen;
  for (const Point& p : o.plan.points) {
    if (!p.spec) continue;
    const SolverSettings& s = p.spec->solver;
    std::string t = std::string(to_string(s.method)) + ", rtol = " + num(s.rtol, 3) + ", atol = " + num(s.atol, 3);
    if (s.max_step_s > 0) t += ", max step " + num(s.max_step_s, 3) + " s";
    seen.insert(t);
  }
  std::string out;
  for (const auto& t : seen) out += (out.empty() ? "" : "; ") + t;
  return out;
}

// The clock time: "2026-12-12 16:08:12 UTC" for people (the markdown), RFC 3339 for the JSON.
std::string utc_now(const char* format) {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

}  // namespace eelab::sweep::paper::report
