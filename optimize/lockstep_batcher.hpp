#pragma once
// Runs several sequential optimizers (one NLopt object per thread: NLopt asks for one point at a
// time) in lockstep, so that their points reach the evaluator in batches that run in parallel on
// the sweep engine: each round takes the next point of every member still running, evaluates the
// round as one batch on the coordinating thread, and hands each member its value.
//
// Deterministic: a round holds the members' points in member order, whatever order the threads
// arrived in. Bounded: every member has an evaluation limit, and once stop() is called (the
// budget is spent, or cancellation) every further point gets the stop value at once.

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

namespace eelab::optimize {

class LockstepBatcher {
 public:
  // `evaluate` scores a round (one value per point, in order); it runs on the thread of run().
  using BatchFunction = std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;
  LockstepBatcher(std::size_t members, BatchFunction evaluate);

  // From member k's thread: its next point; blocks until the round is scored. Nothing once the
  // batcher has stopped (the member should end its optimizer).
  std::optional<double> evaluate(std::size_t member, const std::vector<double>& point);
  // From member k's thread, when its optimizer has returned (also after an exception).
  void finish(std::size_t member);
  // On the coordinating thread: runs rounds until every member has finished.
  void run();
  // Every further point is refused (from the coordinator, e.g. inside `evaluate`).
  void stop();

 private:
  struct Slot {
    bool pending = false, in_round = false, done = false, finished = false;
    std::vector<double> point;
    double value = 0;
  };
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Slot> slots_;
  BatchFunction evaluate_;
  bool stopped_ = false;
};

}  // namespace eelab::optimize
