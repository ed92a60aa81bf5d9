#include "optimize/lockstep_batcher.hpp"

namespace eelab::optimize {

LockstepBatcher::LockstepBatcher(std::size_t members, BatchFunction evaluate)
    : slots_(members), evaluate_(std::move(evaluate)) {}

std::optional<double> LockstepBatcher::evaluate(std::size_t member, const std::vector<double>& point) {
  std::unique_lock lock(mutex_);
  if (stopped_) return std::nullopt;
  Slot& s = slots_[member];
  s.point = point;
  s.pending = true;
  s.done = false;
  wake_.notify_all();
  // A point taken into a round gets its value even when the round stops the batcher.
  wake_.wait(lock, [&] { return s.done || (stopped_ && !s.in_round); });
  if (!s.done) {
    s.pending = false;
    return std::nullopt;
  }
  s.done = false;
  return s.value;
}

void LockstepBatcher::finish(std::size_t member) {
  std::lock_guard lock(mutex_);
  slots_[member].finished = true;
  slots_[member].pending = false;
  wake_.notify_all();
}

void LockstepBatcher::stop() {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  wake_.notify_all();
}

void LockstepBatcher::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    // A round is ready when every member still running has a point waiting.
    wake_.wait(lock, [&] {
      for (const Slot& s : slots_)
        if (!s.finished && !s.pending) return false;
      return true;
    });
    std::vector<std::size_t> members;
    std::vector<std::vector<double>> points;
    for (std::size_t k = 0; k < slots_.size(); ++k)
      if (!slots_[k].finished && slots_[k].pending && !slots_[k].done) {
        members.push_back(k);
        points.push_back(slots_[k].point);
        slots_[k].in_round = true;
      }
    if (members.empty()) {
      bool all_finished = true;
      for (const Slot& s : slots_) all_finished = all_finished && s.finished;
      if (all_finished) return;
      continue;
    }
    lock.unlock();
    std::vector<double> values;
    try {
      values = evaluate_(points);
    } catch (...) {
      lock.lock();
      for (std::size_t k : members) slots_[k].in_round = false;
      stopped_ = true;
      wake_.notify_all();
      // Wait for the members to see the stop and finish, then rethrow.
      wake_.wait(lock, [&] {
        for (const Slot& s : slots_)
          if (!s.finished) return false;
        return true;
      });
      throw;
    }
    lock.lock();
    for (std::size_t i = 0; i < members.size(); ++i) {
      Slot& s = slots_[members[i]];
      s.value = i < values.size() ? values[i] : 0.0;
      s.pending = false;
      s.in_round = false;
      s.done = true;
    }
    wake_.notify_all();
  }
}

}  // namespace eelab::optimize
