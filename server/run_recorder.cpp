#include "server/run_recorder.hpp"

#include <cstdio>

#include "api/run_result_json.hpp"

namespace eelab::server {

db::RunState stored_state(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return db::RunState::completed;
    case RunStatus::time_limit: return db::RunState::time_limit;
    case RunStatus::diverged: return db::RunState::diverged;
    case RunStatus::cancelled: return db::RunState::cancelled;
  }
  return db::RunState::failed;
}

db::RunState stored_state(const std::string& status) {
  if (status == "completed") return db::RunState::completed;
  if (status == "time_limit") return db::RunState::time_limit;
  if (status == "diverged") return db::RunState::diverged;
  if (status == "cancelled") return db::RunState::cancelled;
  return db::RunState::failed;  // invalid, error
}

db::FinishRun finished_run(db::RunState status, std::string message, const RunSpec& spec, const RunResult* result) {
  db::FinishRun f;
  f.status = status;
  f.message = std::move(message);
  if (result) {
    f.result_json = api::result_json(spec, *result).dump();
    if (!result->samples.empty())
      f.samples = db::SampleTable{api::sample_columns(), api::sample_values(result->samples)};
  }
  return f;
}

db::RunState record_finish(db::Store& store, const std::string& id, db::FinishRun f) {
  const db::RunState wanted = f.status;
  try {
    try {
      store.finish_run(id, std::move(f)).get();
      return wanted;
    } catch (const db::InputError& e) {  // a result the store refuses: the run fails, with the reason
      db::FinishRun failed;
      failed.status = db::RunState::failed;
      failed.message = std::string("failed: the result could not be stored: ") + e.what();
      store.finish_run(id, std::move(failed)).get();
    }
  } catch (const db::DatabaseError& e) {
    std::fprintf(stderr, "eelab serve: run %s: its result could not be stored (%s); the run reads failed\n", id.c_str(),
                 e.what());
  } catch (const std::exception& e) {  // already finished, purged, the store closing
    std::fprintf(stderr, "eelab serve: run %s: its end was not recorded: %s\n", id.c_str(), e.what());
  }
  return db::RunState::failed;
}

}  // namespace eelab::server
