#pragma once
// Progress of a sweep as text: a one-line bar for a terminal, a plain line for logs.
#include <string>

#include "sweep/engine.hpp"

namespace eelab::sweep {

// "1m05s", "12s", "0.4s"
std::string format_duration(double seconds);
// "[##########..........]  225/450  41.3 runs/s  ETA 5s  (2 failed)" — `width` is the bar's.
std::string progress_bar(const Progress& p, int width = 30);
// "sweep: 225/450 runs done (skipped 0, failed 2), 41.3 runs/s, elapsed 5s, ETA 5s"
std::string progress_line(const Progress& p, const std::string& prefix = "sweep");

}  // namespace eelab::sweep
