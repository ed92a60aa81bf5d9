#include "server/run_manager.hpp"

#include <algorithm>
#include <boost/asio/post.hpp>

#include "server/io_loop.hpp"

namespace eelab::server {

RunManager::RunManager(int workers, int max_queued, RunCallbacks callbacks, SessionLimits limits, int max_paced)
    : cb_(std::move(callbacks)), limits_(limits), max_queued_(static_cast<std::size_t>(max_queued)),
      max_unpaced_(static_cast<std::size_t>(workers)), max_paced_(static_cast<std::size_t>(max_paced)),
      work_(boost::asio::make_work_guard(io_)) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { run_io_loop(io_, "a simulation worker"); });
}

RunManager::~RunManager() { shutdown(false); }

SubmitResult RunManager::submit(const std::string& id, const RunSpec& spec) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return SubmitResult::stopping;
    if (spec.realtime_factor) {
      if (paced_active_ >= max_paced_) return SubmitResult::too_many_paced;
      ++paced_active_;
      starting_.insert(id);
    } else {
      if (queue_.size() >= max_queued_) return SubmitResult::queue_full;
      queue_.push_back({id, spec});
    }
  }
  if (spec.realtime_factor) launch({id, spec});
  else start_eligible();
  return SubmitResult::accepted;
}

void RunManager::start_eligible() {
  for (;;) {
    Pending job;
    {
      std::lock_guard lock(mutex_);
      if (stopping_ || queue_.empty() || unpaced_active_ >= max_unpaced_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++unpaced_active_;
      starting_.insert(job.id);
    }
    launch(std::move(job));
  }
}

void RunManager::launch(Pending job) {
  boost::asio::post(io_, [this, job = std::move(job)]() mutable {
    const bool paced = job.spec.realtime_factor.has_value();
    const std::string id = job.id;
    auto session = std::make_shared<LiveSession>(io_, id, std::move(job.spec), limits_, cb_.on_finish,
                                                 [this, id, paced] { on_session_done(id, paced); });
    bool stop_now = false;
    {
      std::lock_guard lock(mutex_);
      active_[id] = session;
      starting_.erase(id);
      stop_now = (stopping_ && stop_all_) || stop_requested_.erase(id) > 0;
    }
    // Registered before the store says "running", so that a client that sees "running" finds
    // the session (stream, control, progress).
    if (cb_.on_start) cb_.on_start(id);
    session->start();
    if (stop_now) session->control(LiveSession::Action::stop, [](std::string) {});
  });
}

void RunManager::on_session_done(const std::string& id, bool paced) {
  {
    std::lock_guard lock(mutex_);
    active_.erase(id);
    if (paced) --paced_active_;
    else --unpaced_active_;
  }
  idle_.notify_all();
  start_eligible();
}

bool RunManager::cancel(const std::string& id) {
  std::shared_ptr<LiveSession> s;
  {
    std::unique_lock lock(mutex_);
    auto q = std::find_if(queue_.begin(), queue_.end(), [&](const Pending& p) { return p.id == id; });
    if (q != queue_.end()) {
      queue_.erase(q);
      lock.unlock();
      if (cb_.on_cancel_queued) cb_.on_cancel_queued(id);
      return true;
    }
    if (starting_.count(id)) {
      stop_requested_.insert(id);
      return true;
    }
    auto a = active_.find(id);
    if (a == active_.end()) return false;
    s = a->second;
  }
  s->control(LiveSession::Action::stop, [](std::string) {});
  return true;
}

std::optional<RunProgress> RunManager::progress(const std::string& id) const {
  auto s = session(id);
  if (!s) return std::nullopt;
  return s->progress();
}

std::shared_ptr<LiveSession> RunManager::session(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto a = active_.find(id);
  return a == active_.end() ? nullptr : a->second;
}

bool RunManager::is_active(const std::string& id) const {
  std::lock_guard lock(mutex_);
  return active_.count(id) || starting_.count(id) ||
         std::any_of(queue_.begin(), queue_.end(), [&](const Pending& p) { return p.id == id; });
}

std::size_t RunManager::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t RunManager::running() const {
  std::lock_guard lock(mutex_);
  return active_.size() + starting_.size();
}

std::size_t RunManager::paced_running() const {
  std::lock_guard lock(mutex_);
  return paced_active_;
}

void RunManager::shutdown(bool finish_running) {
  std::deque<Pending> dropped;
  std::vector<std::shared_ptr<LiveSession>> running;
  {
    std::lock_guard lock(mutex_);
    if (threads_.empty()) return;
    stopping_ = true;
    stop_all_ = !finish_running;
    dropped.swap(queue_);
    for (auto& [id, s] : active_) running.push_back(s);
  }
  for (auto& p : dropped)
    if (cb_.on_cancel_queued) cb_.on_cancel_queued(p.id);
  if (!finish_running)
    for (auto& s : running) s->control(LiveSession::Action::stop, [](std::string) {});
  {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [&] { return active_.empty() && starting_.empty(); });
  }
  work_.reset();
  io_.stop();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

}  // namespace eelab::server
