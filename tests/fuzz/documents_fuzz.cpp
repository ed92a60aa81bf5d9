// libFuzzer target: the documents the command line reads besides run requests and sweep files.
// The first byte picks the reader, the rest is the file's text:
//   'p' an optimization problem (optimize::parse_problem_text: `eelab optimize FILE`, and the
//       body of POST /api/v1/optimizations);
//   'g' the paper's grids (sweep::paper::parse_grids: `eelab paper --grids FILE`);
//   'c' / 'j' a sweep's existing CSV / JSON Lines output, read to resume it
//       (sweep::parse_existing_rows: `eelab sweep --out FILE` when FILE exists).
// Refusals must be 4xx ProblemErrors whose documents dump as UTF-8; any other exception or a
// sanitizer report is a finding. An accepted problem's problem_json is accepted again with the
// same variables, objectives and constraints; accepted rows are consistent (no more finished
// hashes than rows, the complete length within the text).
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/json_text.hpp"
#include "fuzz_util.hpp"
#include "optimize/problem.hpp"
#include "sweep/paper.hpp"
#include "sweep/row_io.hpp"

using namespace eelab;

namespace {

void check_problem_round_trip(const std::string& text) {
  const optimize::Problem p = optimize::parse_problem_text(text);
  const std::string again_text = api::dump_json_text(optimize::problem_json(p));
  const optimize::Problem again = optimize::parse_problem_text(again_text);
  if (again.vary.size() != p.vary.size() || again.objectives.size() != p.objectives.size() ||
      again.constraints.size() != p.constraints.size() || again.max_evaluations != p.max_evaluations)
    fuzz::finding("problem_json does not round-trip: " + again_text);
}

void check_grids(const std::string& text) {
  const api::JsonText parsed = api::parse_json_text(text);
  if (!parsed.ok()) return;  // `eelab paper` refuses it as malformed JSON before parse_grids
  (void)sweep::paper::parse_grids(parsed.value, "fuzz");
}

void check_rows(const std::string& text, sweep::OutputFormat format) {
  const sweep::ExistingRows ex = sweep::parse_existing_rows(text, format, "fuzz");
  if (ex.done.size() > ex.rows) fuzz::finding("more finished request hashes than rows");
  if (ex.complete_bytes > text.size()) fuzz::finding("the complete length is beyond the text");
  if (ex.torn_tail != (ex.complete_bytes < text.size()) && format == sweep::OutputFormat::csv)
    fuzz::finding("torn_tail disagrees with complete_bytes");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char kind = static_cast<char>(data[0]);
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (kind) {
      case 'p': check_problem_round_trip(text); break;
      case 'g': check_grids(text); break;
      case 'c': check_rows(text, sweep::OutputFormat::csv); break;
      case 'j': check_rows(text, sweep::OutputFormat::jsonl); break;
      default: break;
    }
  } catch (const api::ProblemError& e) {
    try {
      fuzz::check_problem(e.problem(), "documents");
    } catch (const std::exception& inner) {
      fuzz::unexpected(inner, "writing the document's problem");
    }
  } catch (const std::exception& e) {
    fuzz::unexpected(e, std::string("documents, kind ") + kind);
  }
  return 0;
}
