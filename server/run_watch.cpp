#include "server/run_watch.hpp"

#include <iostream>
#include <vector>

namespace eelab::server {

RunWatch::RunWatch(db::Store& store, std::chrono::milliseconds poll_interval)
    : store_(store), poll_interval_(poll_interval) {
  subscription_ = store_.subscribe([this](const db::StoreEvent& e) {
    {
      std::lock_guard lock(mutex_);
      ++events_;
      if (e.kind == db::StoreEvent::Kind::resync) resync_ = true;
      else if (e.kind == db::StoreEvent::Kind::run) changed_.insert(e.id);
      else return;
    }
    wake_.notify_one();
  });
  thread_ = std::thread([this] { loop(); });
}

RunWatch::~RunWatch() {
  subscription_.reset();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<void> RunWatch::watch(const std::string& id, db::RunState known, Callback callback) {
  std::uint64_t key = 0;
  {
    std::lock_guard lock(mutex_);
    key = next_key_++;
    watchers_[key] = Watcher{id, known, std::make_shared<Callback>(std::move(callback))};
    changed_.insert(id);  // it may have changed between the caller's read and now
  }
  wake_.notify_one();
  std::weak_ptr<RunWatch*> weak = self_;
  return std::shared_ptr<void>(nullptr, [weak, key](void*) {
    if (auto self = weak.lock()) {
      std::lock_guard lock((*self)->mutex_);
      (*self)->watchers_.erase(key);
    }
  });
}

std::uint64_t RunWatch::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

std::size_t RunWatch::watched() const {
  std::lock_guard lock(mutex_);
  return watchers_.size();
}

void RunWatch::loop() {
  std::unique_lock lock(mutex_);
  auto next_poll = std::chrono::steady_clock::now() + poll_interval_;
  while (!stopping_) {
    wake_.wait_until(lock, next_poll, [&] { return stopping_ || resync_ || !changed_.empty(); });
    if (stopping_) return;
    std::set<std::string> ids;
    const bool poll = resync_ || std::chrono::steady_clock::now() >= next_poll;
    for (const auto& entry : watchers_)
      if (poll || changed_.count(entry.second.id)) ids.insert(entry.second.id);
    changed_.clear();
    resync_ = false;
    if (poll) next_poll = std::chrono::steady_clock::now() + poll_interval_;
    if (ids.empty()) continue;
    lock.unlock();
    check(ids);
    lock.lock();
  }
}

void RunWatch::check(const std::set<std::string>& ids) {
  for (const auto& id : ids) {
    std::optional<db::RunRecord> rec;
    try {
      rec = store_.get_run(id);
    } catch (const std::exception& e) {  // the store is unavailable: the next event or poll
      std::cerr << "eelab serve: reading run " << id << " for its stream: " << e.what() << "\n";
      continue;
    }
    std::vector<std::shared_ptr<Callback>> calls;
    {
      std::lock_guard lock(mutex_);
      for (auto it = watchers_.begin(); it != watchers_.end();) {
        Watcher& w = it->second;
        if (w.id != id || (rec && rec->status == w.last)) {
          ++it;
          continue;
        }
        calls.push_back(w.callback);
        if (!rec || db::is_terminal(rec->status)) {
          it = watchers_.erase(it);
        } else {
          w.last = rec->status;
          ++it;
        }
      }
    }
    if (!rec) continue;  // purged meanwhile: its watchers are dropped (their streams time out or close)
    for (const auto& cb : calls) (*cb)(*rec);
  }
}

}  // namespace eelab::server
