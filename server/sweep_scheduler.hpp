#pragma once
// The scheduler of the server's sweeps, without HTTP: each recorded sweep gets a thread that
// waits for its turn (at most --max-sweeps run at once, the oldest queued first), runs its Work
// and stores its final status (completed, cancelled, failed with the reason). It refuses a new
// sweep while the server stops, when --max-pending-sweeps are queued or running, or when the
// same sweep is already queued; it cancels on request and, at shutdown, cancels every sweep and
// joins their threads. The HTTP side (server/sweep_service) turns a Refusal into a response.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "db/store.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

class SweepScheduler {
 public:
  // A queued or running sweep, shared with its thread and its Work.
  struct Live {
    std::atomic<bool> cancel{false};
    std::atomic<double> runs_per_s{0}, eta_s{-1};
    std::atomic<bool> finished{false};
    std::thread thread;
  };
  // What a sweep's thread does: runs the points, storing each finished one; returns whether it
  // was cancelled (an exception marks the sweep failed).
  using Work = std::function<bool(const std::string& id, Live& live)>;

  // Why a sweep was not started.
  struct Refusal {
    enum class Kind { stopping, too_many, already_queued, no_thread } kind;
    std::size_t pending = 0;  // too_many: the sweeps queued or running
    std::string reason;       // no_thread: the system's error
    // The HTTP status the service answers with; also named in the refused sweep's message.
    int status() const { return kind == Kind::already_queued ? 409 : 503; }
  };

  SweepScheduler(db::Store& store, const ServerConfig& config);
  ~SweepScheduler();  // shutdown()
  // Cancels every sweep and waits for their threads; later sweeps are refused (stopping).
  void shutdown();

  // Whether a new sweep may be recorded now (joins the threads of the sweeps that have ended).
  std::optional<Refusal> admit();
  // Queues the recorded sweep and starts its thread. A resumed sweep's `requeue` update (status
  // queued, counts) is applied first. When refused, a new sweep's record is marked cancelled
  // (failed when no thread could be made) so that it does not stay queued.
  std::optional<Refusal> launch(const db::SweepRecord& rec, Work work, std::optional<db::SweepUpdate> requeue);
  // Asks a queued or running sweep to stop; false when it is neither.
  bool cancel(const std::string& id);

  // The rate and ETA (s, negative when unknown) of a queued or running sweep.
  struct Rate {
    double runs_per_s, eta_s;
  };
  std::optional<Rate> rate(const std::string& id) const;

 private:
  void run_queued(const std::string& id, Live& live, const Work& work);
  std::size_t pending() const;              // queued or running sweeps; call with mutex_ held
  std::optional<Refusal> too_many() const;  // at --max-pending-sweeps; call with mutex_ held

  db::Store& store_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Live>> live_;
  std::deque<std::string> waiting_;  // queued sweeps, oldest first
  int running_ = 0;
  std::condition_variable turn_;  // a slot freed, a sweep was cancelled or the server stops
  bool stopping_ = false;
};

}  // namespace eelab::server
