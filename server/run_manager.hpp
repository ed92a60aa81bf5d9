#pragma once
// Runs simulations as LiveSessions on a pool of worker threads (never on an io thread), with a
// bounded queue. At most `workers` unpaced runs are active at once (the others wait in the
// queue); paced runs (realtime_factor) sleep between samples without holding a thread, so up to
// `max_paced` of them run side by side. The manager knows nothing of HTTP or the database: the
// callbacks given at construction record the start and the finished result.

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/live_session.hpp"

namespace eelab::server {

struct RunCallbacks {
  std::function<void(const std::string& id)> on_start;
  // Called on a worker when the run ends (any status); must make the result durable.
  std::function<void(const std::string& id, const RunSpec& spec, const RunResult& result)> on_finish;
  // Called for a queued run that is cancelled before it starts.
  std::function<void(const std::string& id)> on_cancel_queued;
};

enum class SubmitResult { accepted, queue_full, too_many_paced, stopping };

class RunManager {
 public:
  RunManager(int workers, int max_queued, RunCallbacks callbacks, SessionLimits limits = {}, int max_paced = 256);
  ~RunManager();

  SubmitResult submit(const std::string& id, const RunSpec& spec);
  // Cancels a queued run (at once) or stops a running one; false if it is neither.
  bool cancel(const std::string& id);
  std::optional<RunProgress> progress(const std::string& id) const;
  std::shared_ptr<LiveSession> session(const std::string& id) const;  // null unless running
  bool is_active(const std::string& id) const;
  std::size_t queued() const;
  std::size_t running() const;
  std::size_t paced_running() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  // Stops taking work; cancels queued runs; stops running ones unless finish_running.
  // Returns when every run has ended and its result has been recorded.
  void shutdown(bool finish_running);

 private:
  struct Pending {
    std::string id;
    RunSpec spec;
  };
  void launch(Pending job);  // with mutex_ held by the caller released
  void on_session_done(const std::string& id, bool paced);
  void start_eligible();

  RunCallbacks cb_;
  SessionLimits limits_;
  std::size_t max_queued_, max_unpaced_, max_paced_;
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  mutable std::mutex mutex_;
  std::condition_variable idle_;
  std::deque<Pending> queue_;
  std::map<std::string, std::shared_ptr<LiveSession>> active_;
  std::set<std::string> starting_, stop_requested_;  // launched, not yet in active_; stopped before that
  std::size_t unpaced_active_ = 0, paced_active_ = 0;
  bool stopping_ = false, stop_all_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace eelab::server
