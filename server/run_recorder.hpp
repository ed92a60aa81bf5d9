#pragma once
// A finished run as the store's row: the status, message, result document and sample table of a
// RunResult turned into a db::FinishRun, the one conversion that runs (server/run_service.cpp),
// sweep rows (server/sweep_service.cpp) and `eelab worker` (cli/worker_command.cpp) share (an
// optimization's evaluation, already a document, shares the status mapping); and recording it
// for a run whose end must never throw into a worker.
#include <string>

#include "db/store.hpp"
#include "sim/simulate.hpp"

namespace eelab::server {

db::RunState stored_state(RunStatus s);
// A sweep row's or an optimization evaluation's status text ("completed", "time_limit",
// "diverged", "cancelled"; anything else, e.g. "invalid" or "error", is failed).
db::RunState stored_state(const std::string& status);

// The row of a run that ended with `status` and `message`; with a result, its result document
// (api/run_result_json.hpp) and, when it has samples, its sample table.
db::FinishRun finished_run(db::RunState status, std::string message, const RunSpec& spec, const RunResult* result);
inline db::FinishRun finished_run(const RunSpec& spec, const RunResult& result) {
  return finished_run(stored_state(result.status), result.message, spec, &result);
}

// Records a run's end; returns the status it reads now. A store that cannot take it (full,
// read-only, locked by another process) never throws into the worker: the store then records the
// run failed, at once or once it can (db/store.hpp), and this logs what was lost.
db::RunState record_finish(db::Store& store, const std::string& id, db::FinishRun f);

}  // namespace eelab::server
