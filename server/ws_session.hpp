#pragma once
// One WebSocket subscriber of a run's stream. Frames arrive from the simulation side through
// deliver() (any thread; never blocks) into a bounded queue (frames and bytes). When the queue
// is full the oldest `state` frames are dropped — never hello, event, summary — and the client
// is told how many in a `lag` message. A client that shows no sign of reading (no pong, no
// message) for `stall_timeout` is closed with 1008. Pings keep idle connections alive.
// Client messages ({"action": "pause"|"resume"|"stop"}, {"inputs": {...}}) go to on_message.

#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>

#include "server/live_session.hpp"

namespace eelab::server {

struct WsLimits {
  std::size_t max_frames = 256;
  std::size_t max_bytes = 8u << 20;
  std::chrono::seconds stall_timeout{10};
  std::chrono::seconds ping_interval{3};
};

class WsSession : public Subscriber, public std::enable_shared_from_this<WsSession> {
 public:
  using MessageFn = std::function<void(std::shared_ptr<WsSession>, const std::string& text)>;
  using CloseFn = std::function<void(WsSession*)>;

  WsSession(boost::beast::tcp_stream&& stream, WsLimits limits);
  ~WsSession() override;

  // Completes the upgrade; then on_open runs (on the connection's strand).
  void run(boost::beast::http::request<boost::beast::http::string_body> req, std::function<void(std::shared_ptr<WsSession>)> on_open,
           MessageFn on_message, CloseFn on_close);
  void deliver(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind) override;
  // Sends a text message outside the stream (e.g. a reply to a control message).
  void send_text(std::string text);
  void close(boost::beast::websocket::close_code code, std::string reason);
  std::uint64_t dropped() const { return dropped_total_; }

 private:
  struct Item {
    std::shared_ptr<const std::string> bytes;
    bool binary;
    FrameKind kind;
  };
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t);
  void enqueue(Item item);
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t);
  void on_tick();
  void shutdown();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  WsLimits limits_;
  boost::beast::flat_buffer buffer_;
  boost::asio::steady_timer timer_;
  std::function<void(std::shared_ptr<WsSession>)> on_open_;
  MessageFn on_message_;
  CloseFn on_close_;
  std::deque<Item> queue_;
  std::size_t queued_bytes_ = 0;
  std::uint64_t pending_lag_ = 0, dropped_total_ = 0;
  bool writing_ = false, open_ = false, closing_ = false, closed_ = false, pinging_ = false;
  std::chrono::steady_clock::time_point last_activity_, last_ping_;
  std::shared_ptr<const std::string> writing_bytes_;
};

}  // namespace eelab::server
