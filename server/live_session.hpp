#pragma once
// One run as a live session on the simulation pool. The session advances its RunDriver in
// slices on its own strand: as fast as possible (slices of 1 s of sim time, so runs share the
// workers fairly), or paced against the wall clock (realtime_factor sim seconds per second,
// woken by a timer at each output sample — a waiting session holds no thread). It can be
// paused, resumed, stopped and given new inputs between two slices, and fans its samples out to
// subscribers: each frame is encoded once per (fields, encoding) and the bytes are shared
// (the encoding: server/stream_frame.hpp).

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/problem.hpp"
#include "server/cpu_budget.hpp"
#include "server/stream_frame.hpp"
#include "sim/run_driver.hpp"
#include "sim/simulate.hpp"

namespace eelab::server {

// A receiver of encoded frames (a WebSocket connection). deliver() must not block.
class Subscriber {
 public:
  virtual ~Subscriber() = default;
  virtual void deliver(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind) = 0;
  StreamOptions options;
  double last_sent_t = -1e300;
};

struct SessionLimits {
  std::chrono::seconds max_paced_lifetime{3600};  // a paced session is stopped after this
  std::chrono::seconds max_paused{600};           // a paused session is stopped after this
  std::size_t ring_bytes = 512 * 1024;            // state frames kept for reconnects (JSON bytes)
  std::size_t max_kept_events = 2048;             // event frames kept for late subscribers
  CpuBudget* cpu = nullptr;                       // the server's --workers budget (a slot per slice)
};

// Input changes one run takes in all (those of the request plus those made live): the stored
// request must validate again, and it allows 1000 events.
inline constexpr std::size_t kMaxInputChanges = 1000;

struct RunProgress {
  double sim_time_s = 0, distance_m = 0, energy_j = 0;
  double behind_s = 0;  // paced runs: how far the simulation lags the wall clock (sim seconds)
  bool paused = false;
};

class LiveSession : public std::enable_shared_from_this<LiveSession> {
 public:
  using FinishFn = std::function<void(const std::string& id, const RunSpec& spec, const RunResult& result)>;
  LiveSession(boost::asio::io_context& io, std::string id, RunSpec spec, SessionLimits limits, FinishFn on_finish,
              std::function<void()> on_done);

  void start();
  // Control (thread-safe; done is called on the session's strand with "" or an error).
  enum class Action { pause, resume, stop };
  void control(Action action, std::function<void(std::string error)> done);
  // A paced session's realtime factor from now on (0 < factor <= 1000, checked by the caller);
  // the simulated time stays continuous. done("") or an error (not paced, not started, ended).
  void set_rate(double factor, std::function<void(std::string error)> done);
  // New inputs from the next step. `body` is the PATCH body; done gets the event or a problem.
  void change_inputs(nlohmann::json body, std::function<void(nlohmann::json event, std::optional<api::Problem>)> done);
  void subscribe(std::shared_ptr<Subscriber> subscriber);
  void unsubscribe(const Subscriber* subscriber);

  RunProgress progress() const;
  const std::string& id() const { return id_; }
  bool paced() const { return spec_.realtime_factor.has_value(); }
  nlohmann::json hello() const;

 private:
  void tick();
  void schedule_next();
  void finish();
  void on_sample(const Sample& s, const double* x);
  void broadcast(const nlohmann::json& frame, FrameKind kind, std::shared_ptr<const std::string> full_json = nullptr);
  void send_event(nlohmann::json event);
  void check_paused_limit();

  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::steady_timer timer_, pause_timer_;
  std::string id_;
  RunSpec spec_;
  SessionLimits limits_;
  FinishFn on_finish_;
  std::function<void()> on_done_;
  std::unique_ptr<RobotSystem> system_;
  RunHooks hooks_;
  std::unique_ptr<RunDriver> driver_;
  std::vector<std::shared_ptr<Subscriber>> subscribers_;
  struct RingFrame {
    long seq;
    std::shared_ptr<const std::string> json;  // the full frame as JSON text
  };
  std::deque<RingFrame> ring_;
  std::size_t ring_bytes_ = 0;
  long next_seq_ = 0, next_event_seq_ = 0;
  std::vector<nlohmann::json> events_;   // event frames sent (for late subscribers)
  std::vector<InputEvent> live_events_;  // input changes made during the session
  std::size_t next_scheduled_ = 0;       // next of spec_.events (scheduled changes) to apply
  InputEvent drive_;  // the drive now: the request's, changed by each input change (api::initial_drive)
  bool paused_ = false, ended_ = false;
  // Set by a stop request at once (any thread): the slice in progress ends at its next step.
  std::atomic<bool> stop_requested_{false};
  std::chrono::steady_clock::time_point wall_start_, pause_start_;
  std::chrono::steady_clock::duration paused_total_{};
  // Paced time: the simulated time due at paced (pause-free) wall time w is
  // anchor_sim_ + (w − anchor_wall_s_) · rate_; set_rate moves the anchor to the present.
  double rate_ = 0, anchor_sim_ = 0, anchor_wall_s_ = 0;
  double paced_wall_s(std::chrono::steady_clock::time_point at) const;  // since start, pauses excluded
  double paced_target(std::chrono::steady_clock::time_point at) const;
  mutable std::mutex progress_mutex_;
  RunProgress progress_;
  std::optional<nlohmann::json> summary_;
};

}  // namespace eelab::server
