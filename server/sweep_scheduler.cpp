// The scheduler of the server's sweeps (see server/sweep_scheduler.hpp).
#include "server/sweep_scheduler.hpp"

#include <algorithm>
#include <cstdio>
#include <system_error>

namespace eelab::server {

SweepScheduler::SweepScheduler(db::Store& store, const ServerConfig& config) : store_(store), config_(config) {}

SweepScheduler::~SweepScheduler() { shutdown(); }

void SweepScheduler::shutdown() {
  std::map<std::string, std::shared_ptr<Live>> live;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    live = live_;
    for (auto& [id, l] : live) l->cancel = true;
  }
  turn_.notify_all();
  for (auto& [id, l] : live)
    if (l->thread.joinable()) l->thread.join();
}

std::optional<SweepScheduler::Refusal> SweepScheduler::admit() {
  std::lock_guard lock(mutex_);
  if (stopping_) return Refusal{Refusal::Kind::stopping, 0, {}};
  // Join the threads of sweeps that have ended.
  for (auto it = live_.begin(); it != live_.end();) {
    if (it->second->finished) {
      it->second->thread.join();
      it = live_.erase(it);
    } else {
      ++it;
    }
  }
  return too_many();
}

std::optional<SweepScheduler::Refusal> SweepScheduler::too_many() const {
  if (pending() < static_cast<std::size_t>(config_.max_pending_sweeps)) return std::nullopt;
  return Refusal{Refusal::Kind::too_many, pending(), {}};
}

std::optional<SweepScheduler::Refusal> SweepScheduler::launch(const db::SweepRecord& rec, Work work,
                                                              std::optional<db::SweepUpdate> requeue) {
  const std::string id = rec.id;
  const bool resumed = requeue.has_value();
  auto live = std::make_shared<Live>();
  // The thread is made under the lock too: it waits for this lock first, so `live->thread` is
  // assigned before anyone (admit, shutdown) can see the sweep finished and join it.
  std::lock_guard lock(mutex_);
  std::optional<Refusal> refused;
  if (stopping_) refused = Refusal{Refusal::Kind::stopping, 0, {}};
  else if (auto it = live_.find(id); it != live_.end() && !it->second->finished)
    refused = Refusal{Refusal::Kind::already_queued, 0, {}};
  else refused = too_many();  // admit() checked before the record existed; another POST may have come since
  if (refused) {
    if (!resumed) {  // the new record must not stay queued
      db::SweepUpdate u;
      u.status = db::SweepState::cancelled;
      u.message = "not started: the server refused it (HTTP " + std::to_string(refused->status()) + ")";
      store_.update_sweep(id, u).get();
    }
    return refused;
  }
  if (resumed) store_.update_sweep(id, *requeue).get();  // status queued, counts from the stored runs
  if (auto it = live_.find(id); it != live_.end()) {     // the thread of its earlier run has ended
    it->second->thread.join();
    live_.erase(it);
  }
  try {
    live->thread = std::thread([this, id, live, work = std::move(work)] { run_queued(id, *live, work); });
  } catch (const std::system_error& e) {  // no thread: the sweep never enters the queue
    db::SweepUpdate u;
    u.status = db::SweepState::failed;
    u.message = std::string("no thread to run it: ") + e.what();
    store_.update_sweep(id, u).get();
    return Refusal{Refusal::Kind::no_thread, 0, e.what()};
  }
  live_[id] = live;
  waiting_.push_back(id);
  return std::nullopt;
}

void SweepScheduler::run_queued(const std::string& id, Live& live, const Work& work) {
  bool go = false;
  {
    // Wait for this sweep's turn: the oldest queued one takes the next free slot.
    std::unique_lock lock(mutex_);
    turn_.wait(lock, [&] { return live.cancel || (running_ < config_.max_sweeps && waiting_.front() == id); });
    waiting_.erase(std::find(waiting_.begin(), waiting_.end(), id));
    if (!live.cancel) {
      ++running_;
      go = true;
    }
  }
  turn_.notify_all();  // the next in line may be at the front now
  db::SweepUpdate fin;
  fin.status = db::SweepState::cancelled;  // before it started, unless it runs below
  if (go) {
    try {
      db::SweepUpdate started;
      started.status = db::SweepState::running;
      store_.update_sweep(id, started);
      fin.status = work(id, live) ? db::SweepState::cancelled : db::SweepState::completed;
    } catch (const db::DatabaseError& e) {  // the store cannot take the points: the rest can be resumed
      fin.status = db::SweepState::failed;
      fin.message = "failed: a point could not be stored: " + e.cause() + " (" + e.what() + "); POST /api/v1/sweeps/" +
                    id + "/resume runs the rest";
    } catch (const std::exception& e) {  // a store error, a run that threw past the engine
      fin.status = db::SweepState::failed;
      fin.message = std::string("failed: ") + e.what();
    }
    {
      std::lock_guard lock(mutex_);
      --running_;
    }
    turn_.notify_all();
  }
  if (fin.status == db::SweepState::cancelled) {
    std::lock_guard lock(mutex_);
    fin.message = stopping_ ? "cancelled: the server stopped; POST /api/v1/sweeps/" + id + "/resume runs the rest"
                            : std::string("cancelled on request");
  }
  try {
    store_.update_sweep(id, fin).get();
  } catch (const std::exception& e) {  // the store is failing: say so, never take the server down
    std::fprintf(stderr, "eelab serve: sweep %s: its final status was not stored: %s\n", id.c_str(), e.what());
  }
  live.finished = true;
}

std::size_t SweepScheduler::pending() const {
  return static_cast<std::size_t>(
      std::count_if(live_.begin(), live_.end(), [](const auto& kv) { return !kv.second->finished; }));
}

bool SweepScheduler::cancel(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    auto it = live_.find(id);
    if (it == live_.end() || it->second->finished) return false;
    it->second->cancel = true;
  }
  turn_.notify_all();  // a queued sweep stops waiting
  return true;
}

std::optional<SweepScheduler::Rate> SweepScheduler::rate(const std::string& id) const {
  std::lock_guard lock(mutex_);
  if (auto it = live_.find(id); it != live_.end() && !it->second->finished)
    return Rate{it->second->runs_per_s.load(), it->second->eta_s.load()};
  return std::nullopt;
}

}  // namespace eelab::server
