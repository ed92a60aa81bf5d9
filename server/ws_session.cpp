#include "server/ws_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "api/json_text.hpp"

namespace eelab::server {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace http = beast::http;
using Clock = std::chrono::steady_clock;

WsSession::WsSession(ServerStream&& stream, WsLimits limits, std::shared_ptr<void> slot)
    : ws_(std::move(stream)), limits_(limits), timer_(ws_.get_executor()), slot_(std::move(slot)) {}

WsSession::~WsSession() = default;

void WsSession::run(http::request<http::string_body> req, std::function<void(std::shared_ptr<WsSession>)> on_open,
                    MessageFn on_message, CloseFn on_close) {
  on_open_ = std::move(on_open);
  on_message_ = std::move(on_message);
  on_close_ = std::move(on_close);
  beast::get_lowest_layer(ws_).expires_never();
  websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
  t.keep_alive_pings = false;  // our own pings and stall check (on_tick)
  t.idle_timeout = websocket::stream_base::none();
  ws_.set_option(t);
  ws_.set_option(
      websocket::stream_base::decorator([](websocket::response_type& res) { res.set(http::field::server, "eelab"); }));
  ws_.read_message_max(64 * 1024);
  // A pong answering our ping shows the client reads; its own pings and pongs do not.
  ws_.control_callback([this](websocket::frame_type kind, beast::string_view) {
    if (kind == websocket::frame_type::pong && ping_outstanding_) {
      ping_outstanding_ = false;
      last_activity_ = Clock::now();
    }
  });
  ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
}

void WsSession::on_accept(beast::error_code ec) {
  if (ec) return shutdown();
  open_ = true;
  last_activity_ = last_ping_ = last_refill_ = Clock::now();
  tokens_ = limits_.message_burst;
  if (on_open_) on_open_(shared_from_this());
  do_read();
  timer_.expires_after(std::chrono::seconds(1));
  timer_.async_wait([self = shared_from_this()](beast::error_code e) {
    if (!e) self->on_tick();
  });
  do_write();
}

void WsSession::do_read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
}

void WsSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) return shutdown();  // closed by the peer, or a protocol error (Beast has sent the close frame)
  const std::string text = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  if (!admit_message()) {
    if (refused_ > limits_.max_refused_messages) return close(websocket::close_code::policy_error, "too many messages");
    send_text(api::dump_json_text(nlohmann::json{
        {"type", "error"},
        {"detail", "too many messages: the limit is " + std::to_string(static_cast<int>(limits_.max_messages_per_s)) +
                       " per second; this one was ignored"}}));
  } else if (on_message_) {
    try {
      on_message_(shared_from_this(), text);
    } catch (const std::exception& e) {
      std::cerr << "eelab serve: a WebSocket message handler failed: " << e.what() << "\n";
      send_text(api::dump_json_text(
          nlohmann::json{{"type", "error"}, {"detail", std::string("the message failed: ") + e.what()}}));
    } catch (...) {
      std::cerr << "eelab serve: a WebSocket message handler failed\n";
      send_text(R"({"type":"error","detail":"the message failed"})");
    }
  }
  if (closing_ || closed_) return;
  do_read();
}

bool WsSession::admit_message() {
  const auto now = Clock::now();
  tokens_ = std::min(limits_.message_burst,
                     tokens_ + std::chrono::duration<double>(now - last_refill_).count() * limits_.max_messages_per_s);
  last_refill_ = now;
  if (tokens_ >= 1) {
    tokens_ -= 1;
    return true;
  }
  ++refused_;
  return false;
}

void WsSession::deliver(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind) {
  boost::asio::post(ws_.get_executor(),
                    [self = shared_from_this(), item = Item{std::move(bytes), binary, kind}]() mutable {
                      self->enqueue(std::move(item));
                    });
}

void WsSession::send_text(std::string text) {
  deliver(std::make_shared<const std::string>(std::move(text)), false, FrameKind::event);
}

void WsSession::push(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind) {
  enqueue(Item{std::move(bytes), binary, kind});
}

void WsSession::pull() {
  if (pulling_) return;  // push() -> enqueue() -> do_write() comes back here
  pulling_ = true;
  while (source_ && !closed_ && !closing_ && queue_.size() < limits_.max_frames / 2 &&
         queued_bytes_ < limits_.max_bytes / 2) {
    const std::size_t before = queue_.size();
    if (!source_(*this)) source_ = nullptr;
    else if (queue_.size() == before) break;  // made nothing this time
  }
  pulling_ = false;
}

void WsSession::enqueue(Item item) {
  if (closed_ || closing_) return;
  queue_.push_back(std::move(item));
  queued_bytes_ += queue_.back().bytes->size();
  // Over a bound: drop the oldest state frames (never hello, event, summary or lag).
  while (queue_.size() > limits_.max_frames || queued_bytes_ > limits_.max_bytes) {
    auto it = std::find_if(queue_.begin(), queue_.end(), [](const Item& i) { return i.kind == FrameKind::state; });
    if (it == queue_.end()) break;
    queued_bytes_ -= it->bytes->size();
    queue_.erase(it);
    ++pending_lag_;
    ++dropped_total_;
  }
  // Frames that cannot be dropped alone are over the bound: the client does not read.
  if (queue_.size() > limits_.max_frames || queued_bytes_ > limits_.max_bytes)
    return close(websocket::close_code::policy_error, "not reading");
  if (open_ && !pulling_) do_write();
}

void WsSession::do_write() {
  if (closed_ || !open_) return;
  pull();  // frames it makes are queued here, not written from inside it (push() while pulling_)
  if (writing_) return;
  if (pending_lag_ > 0 && !queue_.empty()) {
    // Tell the client what it missed before the next frame it gets.
    const nlohmann::json lag = {{"type", "lag"}, {"dropped", pending_lag_}, {"dropped_total", dropped_total_}};
    pending_lag_ = 0;
    const bool binary = queue_.front().binary;
    std::string bytes;
    if (binary) {
      const auto v = nlohmann::json::to_msgpack(lag);
      bytes.assign(v.begin(), v.end());
    } else {
      bytes = lag.dump();
    }
    queue_.push_front({std::make_shared<const std::string>(std::move(bytes)), binary, FrameKind::lag});
    queued_bytes_ += queue_.front().bytes->size();
  }
  if (queue_.empty()) {
    if (closing_)
      ws_.async_close(websocket::close_code::normal,
                      [self = shared_from_this()](beast::error_code) { self->shutdown(); });
    return;
  }
  Item item = std::move(queue_.front());
  queue_.pop_front();
  queued_bytes_ -= item.bytes->size();
  writing_ = true;
  write_started_ = Clock::now();
  writing_bytes_ = item.bytes;
  ws_.binary(item.binary);
  const bool last = item.kind == FrameKind::summary;
  ws_.async_write(boost::asio::buffer(*writing_bytes_),
                  [self = shared_from_this(), last](beast::error_code ec, std::size_t n) {
                    self->on_write(ec, n);
                    if (!ec && last) self->close(websocket::close_code::normal, "run ended");
                  });
}

void WsSession::on_write(beast::error_code ec, std::size_t) {
  writing_ = false;
  writing_bytes_.reset();
  if (ec) return shutdown();
  do_write();
}

void WsSession::close(websocket::close_code code, std::string reason) {
  boost::asio::dispatch(ws_.get_executor(), [self = shared_from_this(), code, reason] {
    if (self->closed_ || self->closing_) return;
    self->closing_ = true;
    if (code == websocket::close_code::normal && (self->writing_ || !self->queue_.empty())) return;  // after the queue
    self->queue_.clear();
    self->queued_bytes_ = 0;
    auto finish = [self](beast::error_code) { self->shutdown(); };
    if (self->writing_) {
      // A write is stuck: the peer is not reading, so no close frame can reach it.
      beast::get_lowest_layer(self->ws_).close();
      self->shutdown();
      return;
    }
    self->ws_.async_close(websocket::close_reason(code, reason), finish);
  });
}

void WsSession::on_tick() {
  if (closed_) return;
  const auto now = Clock::now();
  const bool write_stuck = writing_ && now - write_started_ > limits_.stall_timeout;
  if (write_stuck || now - last_activity_ > limits_.stall_timeout) {
    // No pong or message for stall_timeout: the client is not reading (1008, policy violation).
    close(websocket::close_code::policy_error, "not reading");
  } else if (now - last_ping_ >= limits_.ping_interval && !pinging_ && !closing_) {
    pinging_ = true;
    ping_outstanding_ = true;
    last_ping_ = now;
    ws_.async_ping({}, [self = shared_from_this()](beast::error_code) { self->pinging_ = false; });
  }
  // A close that did not complete within a few seconds ends with the TCP connection.
  if (closing_ && now - last_activity_ > limits_.stall_timeout + std::chrono::seconds(5)) {
    beast::get_lowest_layer(ws_).close();
    return shutdown();
  }
  timer_.expires_after(std::chrono::seconds(1));
  timer_.async_wait([self = shared_from_this()](beast::error_code e) {
    if (!e) self->on_tick();
  });
}

void WsSession::shutdown() {
  if (closed_) return;
  closed_ = true;
  timer_.cancel();
  queue_.clear();
  source_ = nullptr;
  if (on_close_) on_close_(this);
}

}  // namespace eelab::server
