#include "server/live_session.hpp"

#include <algorithm>
#include <boost/asio/post.hpp>
#include <cmath>

#include "api/json_text.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"

namespace eelab::server {

using nlohmann::json;
namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

namespace {
const char* action_name(LiveSession::Action a) {
  return a == LiveSession::Action::pause ? "pause" : a == LiveSession::Action::resume ? "resume" : "stop";
}
}  // namespace

LiveSession::LiveSession(asio::io_context& io, std::string id, RunSpec spec, SessionLimits limits, FinishFn on_finish,
                         std::function<void()> on_done)
    : strand_(asio::make_strand(io)), timer_(strand_), pause_timer_(strand_), id_(std::move(id)),
      spec_(std::move(spec)), limits_(limits), on_finish_(std::move(on_finish)), on_done_(std::move(on_done)),
      drive_(api::initial_drive(spec_)) {}

void LiveSession::start() {
  asio::post(strand_, [self = shared_from_this()] {
    self->system_ = make_robot_system(self->spec_);
    self->hooks_.keep_samples = true;
    self->hooks_.cancel = &self->stop_requested_;
    self->hooks_.on_sample = [raw = self.get()](const Sample& s, const double* x) { raw->on_sample(s, x); };
    try {
      self->driver_ = std::make_unique<RunDriver>(*self->system_, self->spec_.stop, self->spec_.solver,
                                                  self->spec_.output, self->hooks_);
    } catch (const std::exception& e) {
      RunResult r;
      r.status = RunStatus::diverged;
      r.message = std::string("run failed: ") + e.what();
      self->ended_ = true;
      if (self->on_finish_) self->on_finish_(self->id_, self->spec_, r);
      if (self->on_done_) self->on_done_();
      return;
    }
    self->wall_start_ = Clock::now();
    self->rate_ = self->spec_.realtime_factor.value_or(0.0);
    self->send_event({{"event", "status"}, {"status", "running"}, {"t_s", 0.0}});
    self->tick();
  });
}

double LiveSession::paced_wall_s(Clock::time_point at) const {
  return std::chrono::duration<double>(at - wall_start_ - paused_total_).count();
}

double LiveSession::paced_target(Clock::time_point at) const {
  return anchor_sim_ + (paced_wall_s(at) - anchor_wall_s_) * rate_;
}

void LiveSession::tick() {
  if (ended_ || paused_) return;
  double target;
  if (spec_.realtime_factor) {
    const auto now = Clock::now();
    if (now - wall_start_ - paused_total_ > limits_.max_paced_lifetime) {
      driver_->cancel();
      finish();
      return;
    }
    target = paced_target(now);
  } else {
    target = driver_->now() + 1.0;  // one second of sim time per slice
  }
  // Scheduled input changes (a replayed record) apply at their times.
  bool done = false;
  while (!done && next_scheduled_ < spec_.events.size() && spec_.events[next_scheduled_].t_s <= target) {
    const InputEvent& e = spec_.events[next_scheduled_++];
    done = driver_->advance(e.t_s);
    if (!done) {
      system_->apply(driver_->now(), e);
      driver_->restart_at_now();
      drive_.merge(e);
    }
  }
  if (!done) {
    CpuBudget::Slot slot(limits_.cpu);
    done = driver_->advance(target);
  }
  if (done && stop_requested_.load()) send_event({{"event", "stop"}, {"t_s", driver_->now()}});
  {
    std::lock_guard lock(progress_mutex_);
    if (spec_.realtime_factor) {
      progress_.behind_s = std::max(0.0, paced_target(Clock::now()) - driver_->now());
    }
  }
  if (done) return finish();
  schedule_next();
}

void LiveSession::schedule_next() {
  if (!spec_.realtime_factor) {
    asio::post(strand_, [self = shared_from_this()] { self->tick(); });
    return;
  }
  // Wake at the wall time of the next output sample (or in 20 ms of sim-paced time without samples).
  const double rate = spec_.output.rate_hz > 0 ? spec_.output.rate_hz : 50.0;
  const double t_next = (std::floor(driver_->now() * rate + 1e-9) + 1.0) / rate;
  const auto wake = wall_start_ + paused_total_ +
                    std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(anchor_wall_s_ + (t_next - anchor_sim_) / rate_));
  timer_.expires_at(wake);
  timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec) self->tick();
  });
}

void LiveSession::finish() {
  if (ended_) return;
  ended_ = true;
  timer_.cancel();
  pause_timer_.cancel();
  RunResult result = driver_->finish();
  // The input changes become part of the run's record: the scheduled ones that applied and the
  // live ones, in time order.
  RunSpec recorded = spec_;
  recorded.events.resize(next_scheduled_);
  recorded.events.insert(recorded.events.end(), live_events_.begin(), live_events_.end());
  std::stable_sort(recorded.events.begin(), recorded.events.end(),
                   [](const InputEvent& a, const InputEvent& b) { return a.t_s < b.t_s; });
  const json result_doc = api::result_json(recorded, result);
  if (on_finish_) on_finish_(id_, recorded, result);
  summary_ = json{{"type", "summary"}, {"run_id", id_}, {"status", to_string(result.status)}, {"result", result_doc}};
  send_event({{"event", "status"}, {"status", to_string(result.status)}, {"t_s", result.time_s}});
  broadcast(*summary_, FrameKind::summary);
  subscribers_.clear();
  if (on_done_) on_done_();
}

void LiveSession::on_sample(const Sample& s, const double* x) {
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
  json f = {{"type", "state"},      {"seq", next_seq_++},         {"t", s.t_s},
            {"wall_ms", wall_ms},   {"distance_m", s.distance_m}, {"speed_m_s", s.speed_m_s},
            {"power_w", s.power_w}, {"energy_j", s.energy_j}};
  api::robot(spec_.robot).write_frame(*system_, s, x, f);
  {
    std::lock_guard lock(progress_mutex_);
    progress_.sim_time_s = s.t_s;
    progress_.distance_m = s.distance_m;
    progress_.energy_j = s.energy_j;
  }
  auto text = encode_frame(f, kAllFields, false);
  ring_.push_back({f["seq"].get<long>(), text});
  ring_bytes_ += text->size();
  while (ring_bytes_ > limits_.ring_bytes && ring_.size() > 1) {
    ring_bytes_ -= ring_.front().json->size();
    ring_.pop_front();
  }
  broadcast(f, FrameKind::state, text);
}

void LiveSession::broadcast(const json& frame, FrameKind kind, std::shared_ptr<const std::string> full_json) {
  if (subscribers_.empty()) return;
  // Encode once per (fields, encoding) among the subscribers that take this frame.
  std::vector<std::pair<unsigned, std::shared_ptr<const std::string>>> cache;
  if (full_json) cache.emplace_back(kAllFields, full_json);
  const double t = kind == FrameKind::state ? frame["t"].get<double>() : 0.0;
  const bool last = kind == FrameKind::state && ended_;
  for (auto& sub : subscribers_) {
    if (kind == FrameKind::state && !last) {
      if (t - sub->last_sent_t < 1.0 / sub->options.rate_hz - 1e-9) continue;  // per-subscriber decimation
      sub->last_sent_t = t;
    }
    const unsigned key =
        (kind == FrameKind::state ? sub->options.fields : kAllFields) | (sub->options.msgpack ? 0x100u : 0u);
    std::shared_ptr<const std::string> bytes;
    for (auto& [k, b] : cache)
      if (k == key) bytes = b;
    if (!bytes) {
      bytes = encode_frame(frame, key & 0xffu, sub->options.msgpack);
      cache.emplace_back(key, bytes);
    }
    sub->deliver(bytes, sub->options.msgpack, kind);
  }
}

void LiveSession::send_event(json event) {
  event["type"] = "event";
  event["event_seq"] = next_event_seq_++;
  event["last_seq"] = next_seq_ - 1;
  events_.push_back(event);
  // Kept for late subscribers: the first (the start) and the newest ones.
  if (events_.size() > limits_.max_kept_events) events_.erase(events_.begin() + 1);
  broadcast(event, FrameKind::event);
}

json LiveSession::hello() const {
  json h = {
      {"type", "hello"},
      {"run_id", id_},
      {"robot", to_string(spec_.robot)},
      {"output_rate_hz", spec_.output.rate_hz},
      {"realtime_factor", spec_.realtime_factor ? json(rate_ > 0 ? rate_ : *spec_.realtime_factor) : json(nullptr)},
      {"last_seq", next_seq_ - 1},
      {"status", ended_    ? "ended"
                 : paused_ ? "paused"
                           : "running"}};
  api::robot(spec_.robot).write_hello(spec_, h);
  return h;
}

void LiveSession::subscribe(std::shared_ptr<Subscriber> sub) {
  asio::post(strand_, [self = shared_from_this(), sub] {
    json h = self->hello();
    h["stream_rate_hz"] = sub->options.rate_hz;
    sub->deliver(encode_frame(h, kAllFields, sub->options.msgpack), sub->options.msgpack, FrameKind::hello);
    for (const auto& e : self->events_)
      sub->deliver(encode_frame(e, kAllFields, sub->options.msgpack), sub->options.msgpack, FrameKind::event);
    if (sub->options.since) {
      // Replay what the ring still holds after `since`; tell the client what it no longer holds.
      const long since = *sub->options.since;
      const long first = self->ring_.empty() ? self->next_seq_ : self->ring_.front().seq;
      if (since + 1 < first) {
        const json lag = {{"type", "lag"}, {"dropped", first - since - 1}, {"reason", "older than the replay ring"}};
        sub->deliver(encode_frame(lag, kAllFields, sub->options.msgpack), sub->options.msgpack, FrameKind::lag);
      }
      const bool as_is = sub->options.fields == kAllFields && !sub->options.msgpack;
      for (const auto& f : self->ring_)
        if (f.seq > since)
          sub->deliver(as_is ? f.json : encode_frame(json::parse(*f.json), sub->options.fields, sub->options.msgpack),
                       sub->options.msgpack, FrameKind::state);
    }
    if (self->summary_) {
      sub->deliver(encode_frame(*self->summary_, kAllFields, sub->options.msgpack), sub->options.msgpack,
                   FrameKind::summary);
      return;
    }
    self->subscribers_.push_back(sub);
  });
}

void LiveSession::unsubscribe(const Subscriber* sub) {
  asio::post(strand_, [self = shared_from_this(), sub] {
    auto& v = self->subscribers_;
    v.erase(std::remove_if(v.begin(), v.end(), [&](const auto& s) { return s.get() == sub; }), v.end());
  });
}

void LiveSession::control(Action action, std::function<void(std::string)> done) {
  // The flag ends a slice in progress; set before start(), it ends the run at its first slice
  // (a stop that races the start is kept, not lost).
  if (action == Action::stop) stop_requested_ = true;
  asio::post(strand_, [self = shared_from_this(), action, done] {
    // A stop that ended the slice in progress has been done (and its event sent) by tick().
    if (self->ended_) return done(action == Action::stop && self->stop_requested_ ? "" : "the run has already ended");
    if (!self->driver_) return done(action == Action::stop ? "" : "the run has not started yet");
    const double t = self->driver_->now();
    switch (action) {
      case Action::pause:
        if (self->paused_) return done("the run is already paused");
        self->paused_ = true;
        self->pause_start_ = Clock::now();
        self->timer_.cancel();
        self->pause_timer_.expires_after(self->limits_.max_paused);
        self->pause_timer_.async_wait([self](const boost::system::error_code& ec) {
          if (!ec && self->paused_ && !self->ended_) {
            self->send_event({{"event", "stop"}, {"t_s", self->driver_->now()}, {"reason", "paused for too long"}});
            self->driver_->cancel();
            self->finish();
          }
        });
        break;
      case Action::resume:
        if (!self->paused_) return done("the run is not paused");
        self->paused_ = false;
        self->paused_total_ += Clock::now() - self->pause_start_;
        self->pause_timer_.cancel();
        break;
      case Action::stop: break;
    }
    {
      std::lock_guard lock(self->progress_mutex_);
      self->progress_.paused = self->paused_;
    }
    self->send_event({{"event", action_name(action)}, {"t_s", t}});
    done("");
    if (action == Action::stop) {
      self->driver_->cancel();
      self->finish();
    } else if (action == Action::resume) {
      self->tick();
    }
  });
}

void LiveSession::set_rate(double factor, std::function<void(std::string error)> done) {
  asio::post(strand_, [self = shared_from_this(), factor, done] {
    if (self->ended_) return done("the run has already ended");
    if (!self->driver_) return done("the run has not started yet");
    if (!self->spec_.realtime_factor) return done("only a paced session (realtime_factor in the request) has a rate");
    // Re-anchor at the present (while paused: at the pause), so no simulated time jumps.
    const auto at = self->paused_ ? self->pause_start_ : Clock::now();
    self->anchor_sim_ = self->paced_target(at);
    self->anchor_wall_s_ = self->paced_wall_s(at);
    self->rate_ = factor;
    self->send_event({{"event", "rate"}, {"t_s", self->driver_->now()}, {"realtime_factor", factor}});
    done("");
    if (!self->paused_) {
      self->timer_.cancel();  // its wait ends with operation_aborted and does not tick
      self->tick();
    }
  });
}

void LiveSession::change_inputs(json body, std::function<void(json, std::optional<api::Problem>)> done) {
  asio::post(strand_, [self = shared_from_this(), body = std::move(body), done] {
    api::Problem conflict;
    conflict.status = 409;
    conflict.title = "Run not running";
    if (self->ended_ || !self->driver_) {
      conflict.detail = "the run has ended or not started";
      return done(nullptr, conflict);
    }
    InputEvent e;
    try {
      e = api::parse_input_change(body, self->spec_, self->drive_);
    } catch (const api::ProblemError& err) {
      return done(nullptr, err.problem());
    }
    if (self->spec_.events.size() + self->live_events_.size() >= kMaxInputChanges) {
      conflict.title = "Too many input changes";
      conflict.detail = "a run takes at most " + std::to_string(kMaxInputChanges) +
                        " input changes (its request's events included); this one was refused";
      return done(nullptr, conflict);
    }
    e.t_s = self->driver_->now();
    self->system_->apply(e.t_s, e);
    self->driver_->restart_at_now();
    self->live_events_.push_back(e);
    self->drive_.merge(e);
    json ev = {{"event", "inputs"}, {"t_s", e.t_s}};
    api::robot(self->spec_.robot).write_change(e, ev);
    self->send_event(ev);
    done(self->events_.back(), std::nullopt);
  });
}

RunProgress LiveSession::progress() const {
  std::lock_guard lock(progress_mutex_);
  return progress_;
}

}  // namespace eelab::server
