// server/run_recorder: the one RunResult → stored row conversion of runs, sweeps and optimizations.
#include "server/run_recorder.hpp"

#include <gtest/gtest.h>

#include "api/run_result_json.hpp"
#include "sim/simulate.hpp"
#include "tests/support/run_specs.hpp"

namespace eelab::server {
namespace {

// The enum and the text of each status name the same stored state (the text is RunStatus's
// to_string, as sweep rows and evaluations carry it); unknown texts are failures.
TEST(RunRecorder, StatusTextAndEnumMapToTheSameState) {
  for (RunStatus s : {RunStatus::completed, RunStatus::time_limit, RunStatus::diverged, RunStatus::cancelled})
    EXPECT_EQ(stored_state(s), stored_state(std::string(to_string(s)))) << to_string(s);
  EXPECT_EQ(stored_state(RunStatus::completed), db::RunState::completed);
  EXPECT_EQ(stored_state(RunStatus::cancelled), db::RunState::cancelled);
  EXPECT_EQ(stored_state(std::string("invalid")), db::RunState::failed);
  EXPECT_EQ(stored_state(std::string("error")), db::RunState::failed);
}

// A finished run's row holds its result document and samples exactly as the API writes them.
TEST(RunRecorder, RowOfAResultHoldsItsDocumentAndSamples) {
  const RunSpec spec = test::quick_run();
  const RunResult result = simulate(spec);
  ASSERT_FALSE(result.samples.empty());
  const db::FinishRun f = finished_run(spec, result);
  EXPECT_EQ(f.status, stored_state(result.status));
  EXPECT_EQ(f.message, result.message);
  EXPECT_EQ(f.result_json, api::result_json(spec, result).dump());
  ASSERT_TRUE(f.samples);
  EXPECT_EQ(f.samples->columns, api::sample_columns());
  EXPECT_EQ(f.samples->values, api::sample_values(result.samples));
}

// A row without a result (an invalid sweep point, a run cancelled before it started) stores
// only its status and message.
TEST(RunRecorder, RowWithoutAResultHasNoDocument) {
  const db::FinishRun f = finished_run(db::RunState::cancelled, "cancelled", test::quick_run(), nullptr);
  EXPECT_EQ(f.status, db::RunState::cancelled);
  EXPECT_EQ(f.message, "cancelled");
  EXPECT_TRUE(f.result_json.empty());
  EXPECT_FALSE(f.samples);
}

}  // namespace
}  // namespace eelab::server
