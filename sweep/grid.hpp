#pragma once
// A sweep definition (a base run request plus axes), its Cartesian product and the grid
// points, each parsed and validated into a RunSpec with its request hash.
//
// Sweep file (JSON):
//   {"base": {...run request, as for `eelab simulate`...},
//    "axes": [{"path": "links", "values": [5, 10, 20]},
//             {"path": "gait.alpha_deg", "range": {"from": 10, "to": 90, "step": 10}}]}
// The first axis varies slowest (nested loops in the order given).

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "api/problem.hpp"
#include "sim/run_spec.hpp"
#include "sweep/axis.hpp"

namespace eelab::sweep {

struct SweepSpec {
  nlohmann::json base = nlohmann::json::object();
  std::vector<Axis> axes;
};

// Throws ProblemError: unknown keys, a base that is not an object, malformed axes, two axes on
// the same field, a product larger than kMaxPoints.
SweepSpec parse_sweep_spec(const nlohmann::json& j);
// As above from text (malformed JSON: a ProblemError with status 400).
SweepSpec parse_sweep_spec_text(const std::string& text);
nlohmann::json sweep_spec_json(const SweepSpec& spec);  // axes written as value lists

// Number of points of the product; throws ProblemError above kMaxPoints.
std::size_t grid_size(const std::vector<Axis>& axes);
// Two axes on the same field (also "links" vs "snake.links") are an error.
void check_axes(const std::vector<Axis>& axes);

// Named values that label a point: the axes' values for a sweep, or any columns (the paper
// adds "subfigure"). They become the leading columns of the point's result row.
using Columns = std::vector<std::pair<std::string, nlohmann::json>>;

struct Point {
  std::size_t index = 0;                // position in the grid
  Columns columns;                      // labels (axis values)
  std::optional<RunSpec> spec;          // absent when the request is invalid
  std::optional<api::Problem> problem;  // why it is invalid
  nlohmann::json invalid_request;       // the request as built, kept only when invalid
  std::string hash;                     // api::request_hash of the spec; for an invalid request, FNV-1a of its text
};

// Parse `request` into a point (never throws for an invalid request: it records the problem).
Point make_point(std::size_t index, Columns columns, const nlohmann::json& request);
// The normalized default request per robot name, filled as needed (api::default_request_for).
using DefaultRequests = std::map<std::string, nlohmann::json>;
// The point of `base` with each (path, value) of `settings` set (api::set_field over the robot's
// defaults; the settings become the point's columns) and parsed: what expand() does for each
// grid point, and what the optimizer (optimize/) does for each point it tries.
Point point_with(std::size_t index, const nlohmann::json& base, Columns settings, DefaultRequests& defaults);
Point point_with(std::size_t index, const nlohmann::json& base, Columns settings);
// The Cartesian product of the axes over the base, every point parsed.
std::vector<Point> expand(const SweepSpec& spec);
// Throws a ProblemError (422, /problems/invalid-sweep) listing every distinct field error of
// the invalid points, with how many points have it and the first such point's values.
void require_valid(const std::vector<Point>& points);

// 64-bit FNV-1a as 16 hex digits (the same function api::request_hash applies).
std::string fnv1a_hex(const std::string& text);
// A value as a column cell: strings bare, everything else as compact JSON.
std::string cell_text(const nlohmann::json& value);

}  // namespace eelab::sweep
