#include "db/records.hpp"

#include <array>
#include <cstdio>

namespace eelab::db {

namespace {

using namespace std::chrono;

bool digits(const std::string& s, std::size_t pos, std::size_t n, int& out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  out = v;
  return true;
}

}  // namespace

std::string format_utc(Timestamp t) {
  const auto ms = floor<milliseconds>(t);
  const auto day = floor<days>(ms);
  const year_month_day ymd{day};
  const hh_mm_ss<milliseconds> tod{ms - day};
  std::array<char, 40> buf{};
  std::snprintf(buf.data(), buf.size(), "%04d-%02u-%02uT%02d:%02d:%02d.%03dZ", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
                static_cast<int>(tod.hours().count()), static_cast<int>(tod.minutes().count()),
                static_cast<int>(tod.seconds().count()), static_cast<int>(tod.subseconds().count()));
  return buf.data();
}

std::optional<Timestamp> parse_utc(const std::string& s) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, sec = 0;
  if (!digits(s, 0, 4, y) || s.size() < 10 || s[4] != '-' || !digits(s, 5, 2, mo) || s[7] != '-' || !digits(s, 8, 2, d))
    return std::nullopt;
  const year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)}, day{static_cast<unsigned>(d)}};
  if (!ymd.ok()) return std::nullopt;
  sys_time<nanoseconds> t = sys_days{ymd};
  if (s.size() == 10) return time_point_cast<Timestamp::duration>(t);
  std::size_t p = 10;
  if (s[p] != 'T' && s[p] != 't' && s[p] != ' ') return std::nullopt;
  ++p;
  if (!digits(s, p, 2, h) || p + 2 >= s.size() || s[p + 2] != ':' || !digits(s, p + 3, 2, mi)) return std::nullopt;
  p += 5;
  long long frac_ns = 0;
  if (p < s.size() && s[p] == ':') {
    if (!digits(s, p + 1, 2, sec)) return std::nullopt;
    p += 3;
    if (p < s.size() && (s[p] == '.' || s[p] == ',')) {
      ++p;
      const std::size_t start = p;
      long long scale = 100'000'000;
      while (p < s.size() && s[p] >= '0' && s[p] <= '9') {
        frac_ns += (s[p] - '0') * scale;
        scale /= 10;
        ++p;
      }
      if (p == start) return std::nullopt;
    }
  }
  if (h > 23 || mi > 59 || sec > 60) return std::nullopt;  // 60: a leap second, read as :59 + 1 s
  t += hours{h} + minutes{mi} + seconds{sec} + nanoseconds{frac_ns};
  if (p >= s.size()) return std::nullopt;  // a zone is required
  if ((s[p] == 'Z' || s[p] == 'z') && p + 1 == s.size()) return time_point_cast<Timestamp::duration>(t);
  if (s[p] != '+' && s[p] != '-') return std::nullopt;
  int oh = 0, om = 0;
  if (s.size() != p + 6 || !digits(s, p + 1, 2, oh) || s[p + 3] != ':' || !digits(s, p + 4, 2, om) || oh > 23 ||
      om > 59)
    return std::nullopt;
  const minutes offset{oh * 60 + om};
  t += (s[p] == '+') ? -offset : offset;
  return time_point_cast<Timestamp::duration>(t);
}

const char* to_string(RunState state) {
  switch (state) {
    case RunState::queued: return "queued";
    case RunState::running: return "running";
    case RunState::completed: return "completed";
    case RunState::time_limit: return "time_limit";
    case RunState::diverged: return "diverged";
    case RunState::cancelled: return "cancelled";
    case RunState::failed: return "failed";
  }
  return "unknown";
}

std::optional<RunState> parse_run_state(const std::string& text) {
  for (RunState s : {RunState::queued, RunState::running, RunState::completed, RunState::time_limit, RunState::diverged,
                     RunState::cancelled, RunState::failed})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

bool is_terminal(RunState state) { return state != RunState::queued && state != RunState::running; }

const char* to_string(SweepState state) {
  switch (state) {
    case SweepState::queued: return "queued";
    case SweepState::running: return "running";
    case SweepState::completed: return "completed";
    case SweepState::cancelled: return "cancelled";
    case SweepState::failed: return "failed";
  }
  return "unknown";
}

std::optional<SweepState> parse_sweep_state(const std::string& text) {
  for (SweepState s :
       {SweepState::queued, SweepState::running, SweepState::completed, SweepState::cancelled, SweepState::failed})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

}  // namespace eelab::db
