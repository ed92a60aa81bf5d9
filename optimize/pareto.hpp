#pragma once
// Non-dominated points (minimisation of every coordinate): a dominates b when a is no worse in
// every coordinate and better in at least one.
#include <cstddef>
#include <vector>

namespace eelab::optimize {

bool dominates(const std::vector<double>& a, const std::vector<double>& b);
// Indices of the points no other point dominates, points with equal coordinates kept once (the
// first), sorted by the first coordinate then the next ones.
std::vector<std::size_t> non_dominated(const std::vector<std::vector<double>>& points);

}  // namespace eelab::optimize
