#pragma once
// The shared queue of runs that `eelab worker` processes claim (PostgreSQL only; a front end,
// `eelab serve --workers 0`, creates runs with NewRun::for_workers). Workers talk to the
// database only: no protocol between them, no cluster manager.
//
// - claim_run() takes the oldest queued run meant for workers with SELECT … FOR UPDATE SKIP
//   LOCKED, marks it running with this process's owner key, and counts the attempt.
// - Its end goes through Store::finish_run, in one transaction with the result; for a claimed
//   run that succeeds only while this process still holds the claim (a run re-queued meanwhile
//   and claimed again: ConflictError, the late result is dropped), so a result is stored once.
//   Cancelling (a DELETE on the front end) may end it from anywhere; the worker sees that in
//   is_cancelled() and stops.
// - requeue_orphans(): the running runs of workers that have ended (their owner lock is free,
//   kill -9 included) go back to the queue, once: a run whose worker died on its second attempt
//   fails with that message.

#include <cstdint>
#include <optional>
#include <string>

#include "db/store.hpp"

namespace eelab::db {

struct ClaimedRun {
  std::string id;
  std::string normalized_request_json;
  int attempt = 1;  // 1 the first time, 2 after its first worker died
};

class JobQueue {
 public:
  virtual ~JobQueue() = default;
  virtual Store& store() = 0;
  virtual std::optional<ClaimedRun> claim_run() = 0;
  virtual bool is_cancelled(const std::string& id) = 0;  // the run has ended (cancelled) meanwhile
  virtual std::int64_t requeue_orphans() = 0;            // runs re-queued or failed
};

}  // namespace eelab::db
