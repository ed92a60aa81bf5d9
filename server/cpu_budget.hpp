#pragma once
// One CPU budget for the whole server (--workers): every simulation slice of a run and every
// sweep point holds one of `workers` slots while it computes, so runs, sweeps and paced sessions
// together never have more simulations on the cores than --workers. A slot is held for one
// slice of a run (about 1 s of simulated time) or one sweep point, then given back.
#include <condition_variable>
#include <mutex>

namespace eelab::server {

class CpuBudget {
 public:
  explicit CpuBudget(int slots) : free_(slots > 0 ? slots : 1) {}
  int free_slots() const {
    std::lock_guard lock(mutex_);
    return free_;
  }

  // Holds one slot for its lifetime (waits for one first).
  class Slot {
   public:
    explicit Slot(CpuBudget* budget) : budget_(budget) {
      if (!budget_) return;
      std::unique_lock lock(budget_->mutex_);
      budget_->freed_.wait(lock, [this] { return budget_->free_ > 0; });
      --budget_->free_;
    }
    ~Slot() {
      if (!budget_) return;
      {
        std::lock_guard lock(budget_->mutex_);
        ++budget_->free_;
      }
      budget_->freed_.notify_one();
    }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;

   private:
    CpuBudget* budget_;
  };

 private:
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  int free_;
};

}  // namespace eelab::server
