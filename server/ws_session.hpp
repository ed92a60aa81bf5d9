#pragma once
// One WebSocket subscriber of a run's stream. Frames arrive from the simulation side through
// deliver() (any thread; never blocks) into a bounded queue (frames and bytes). When the queue
// is full the oldest `state` frames are dropped — never hello, event, summary — and the client
// is told how many in a `lag` message. A client that shows no sign of reading (no pong, no
// message) for `stall_timeout` is closed with 1008. Pings keep idle connections alive.
// Client messages ({"action": "pause"|"resume"|"stop"}, {"inputs": {...}}) go to on_message.
//
// Limits (docs/reliability.md): the queue is bounded in frames and bytes for every frame kind —
// when frames that cannot be dropped (replies, events) alone exceed it, the client is not
// reading and is closed with 1008. Only the client's pongs to our pings count as reading (and a
// write pending for stall_timeout as not reading): messages the client sends do not keep a
// non-reading client open.
// Inbound messages are limited to `max_messages_per_s` (burst `message_burst`); a message over
// the rate gets an error reply, and a client far over it is closed with 1008. An exception in
// on_message is answered with an error frame and logged; it never leaves the io thread.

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
#include "server/server_stream.hpp"
#include "server/stream_message.hpp"

namespace eelab::server {

struct WsLimits {
  std::size_t max_frames = 256;
  std::size_t max_bytes = 8u << 20;
  std::chrono::seconds stall_timeout{10};
  std::chrono::seconds ping_interval{3};
  double max_messages_per_s = 50;  // inbound message rate (token bucket)
  double message_burst = 100;
  int max_refused_messages = 200;  // refused over the rate before the connection is closed
};

class WsSession : public Subscriber, public std::enable_shared_from_this<WsSession> {
 public:
  using MessageFn = std::function<void(std::shared_ptr<WsSession>, const std::string& text)>;
  using CloseFn = std::function<void(WsSession*)>;

  // `slot` (the connection's ConnectionSlot) is held while the connection lives.
  WsSession(ServerStream&& stream, WsLimits limits, std::shared_ptr<void> slot = nullptr);
  ~WsSession() override;

  // Completes the upgrade; then on_open runs (on the connection's strand).
  void run(boost::beast::http::request<boost::beast::http::string_body> req,
           std::function<void(std::shared_ptr<WsSession>)> on_open, MessageFn on_message, CloseFn on_close);
  void deliver(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind) override;
  // Sends a text message outside the stream (e.g. a reply to a control message).
  void send_text(std::string text);
  void close(boost::beast::websocket::close_code code, std::string reason);
  // Frames made on demand (a replay of stored samples): called on the connection's strand
  // whenever the queue is below half its bound, it push()es some frames and returns false once
  // it has no more. Set before run(); never lets the queue overflow, so nothing is dropped.
  using Source = std::function<bool(WsSession&)>;
  void set_source(Source source) { source_ = std::move(source); }
  void push(std::shared_ptr<const std::string> bytes, bool binary, FrameKind kind);  // on the strand
  StreamClient client;  // what the client may do (server/stream_message.hpp)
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

  boost::beast::websocket::stream<ServerStream> ws_;
  WsLimits limits_;
  boost::beast::flat_buffer buffer_;
  boost::asio::steady_timer timer_;
  std::function<void(std::shared_ptr<WsSession>)> on_open_;
  MessageFn on_message_;
  CloseFn on_close_;
  std::deque<Item> queue_;
  std::size_t queued_bytes_ = 0;
  std::uint64_t pending_lag_ = 0, dropped_total_ = 0;
  bool admit_message();  // the inbound rate limit
  bool writing_ = false, open_ = false, closing_ = false, closed_ = false, pinging_ = false;
  bool ping_outstanding_ = false;  // a ping sent, its pong not yet seen
  // last_activity_: the last sign that the client reads (a pong to our ping).
  std::chrono::steady_clock::time_point last_activity_, last_ping_, write_started_, last_refill_;
  double tokens_ = 0;
  int refused_ = 0;
  std::shared_ptr<const std::string> writing_bytes_;
  Source source_;
  std::shared_ptr<void> slot_;
  void pull();  // asks source_ for frames while the queue has room
  bool pulling_ = false;
};

}  // namespace eelab::server
