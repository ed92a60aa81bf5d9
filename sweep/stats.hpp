#pragma once
// Small statistics for the paper report.
#include <vector>

namespace eelab::sweep {

// Ranks 1..n, ties given the mean of the ranks they span.
std::vector<double> ranks(const std::vector<double>& x);
// Spearman's rank correlation (Pearson correlation of the ranks); NaN when either side is constant
// or the sizes differ or are below 2.
double spearman(const std::vector<double>& x, const std::vector<double>& y);
// Median (mean of the middle two for an even count); NaN for an empty input.
double median(std::vector<double> x);

}  // namespace eelab::sweep
