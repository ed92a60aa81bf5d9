// libFuzzer target: sweep files and axis strings (sweep/grid.*, sweep/axis.*). An input that
// starts with '{' is a sweep file; anything else is a command-line axis "PATH=VALUES" over the
// default base request. Accepted definitions are expanded (when the grid is small), every
// point's problem written as the server would, and the file form re-parsed. Refusals must be
// 4xx ProblemErrors; any other exception or sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/json_text.hpp"
#include "fuzz_util.hpp"
#include "sweep/grid.hpp"

using namespace eelab;

namespace {
constexpr std::size_t kMaxExpanded = 64;  // points expanded per input (each is a full request parse)

void expand_and_check(const sweep::SweepSpec& spec) {
  const std::size_t n = sweep::grid_size(spec.axes);
  if (n > kMaxExpanded) return;
  const auto points = sweep::expand(spec);
  if (points.size() != n)
    fuzz::finding("expand() gave " + std::to_string(points.size()) + " points, grid_size " + std::to_string(n));
  for (const auto& p : points) {
    if (p.problem) fuzz::check_problem(*p.problem, "sweep point");
    if (!p.spec && !p.problem) fuzz::finding("a point with neither a spec nor a problem");
    for (const auto& [name, value] : p.columns) (void)(name + sweep::cell_text(value));
  }
  try {
    sweep::require_valid(points);
  } catch (const api::ProblemError& e) {
    fuzz::check_problem(e.problem(), "require_valid");
  }
  // The file form of an accepted sweep is itself an accepted sweep of the same size.
  const nlohmann::json file = sweep::sweep_spec_json(spec);
  const std::string text = api::dump_json_text(file);  // as `eelab sweep --print` writes it
  const auto again = sweep::parse_sweep_spec(file);
  if (sweep::grid_size(again.axes) != n) fuzz::finding("sweep_spec_json does not round-trip: " + text);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    sweep::SweepSpec spec;
    if (!text.empty() && text[0] == '{') {
      spec = sweep::parse_sweep_spec_text(text);
    } else {
      spec.axes.push_back(sweep::parse_axis(text));
      sweep::check_axes(spec.axes);
    }
    expand_and_check(spec);
  } catch (const api::ProblemError& e) {
    try {
      fuzz::check_problem(e.problem(), "sweep");
    } catch (const std::exception& inner) {
      fuzz::unexpected(inner, "writing the sweep's problem");
    }
  } catch (const std::exception& e) {
    fuzz::unexpected(e, "sweep");
  }
  return 0;
}
