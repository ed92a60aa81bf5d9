#pragma once
// One HTTP connection: read a request (header timeout, then body timeout and body limit), hand
// it to the handler, write the response, repeat while keep-alive. The do_x/on_x pairs run on
// the connection's strand. The handler answers through a callback, at once or later from
// another thread (the blocking pool); the answer is written on the connection's strand, so an
// io thread never waits for a handler. An upgrade to WebSocket is decided the same way and then
// takes over the stream and the connection's slot (so WebSocket connections count against
// --max-connections too). A body in pieces (HttpResponse::chunks) is sent with chunked transfer
// encoding: each piece is made off the io thread and written before the next is made.
// Over TLS (ServerStream) the handshake comes first, within the header timeout: a client that sends
// nothing, or no ClientHello, is dropped then, as a plain client that sends no request is.

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>

#include "server/http_message.hpp"
#include "server/server_config.hpp"
#include "server/server_stream.hpp"

namespace eelab::server {

// One open connection, counted against --max-connections while it (or its WebSocket) lives.
class ConnectionSlot {
 public:
  explicit ConnectionSlot(std::shared_ptr<std::atomic<int>> count) : count_(std::move(count)) {}
  ~ConnectionSlot() { count_->fetch_sub(1); }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;

 private:
  std::shared_ptr<std::atomic<int>> count_;
};

// Answers a request; callable from any thread, once.
using Respond = std::function<void(HttpResponse)>;
using RequestHandler = std::function<void(HttpRequest&& request, Respond respond)>;

using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;
// What to do with an upgrade request: refuse it with a response (404, 401, 409), or accept it:
// `accept` then runs on the connection's strand and takes the stream.
struct UpgradeDecision {
  std::optional<HttpResponse> refused;
  std::function<void(ServerStream&& stream, UpgradeRequest&& request, std::shared_ptr<ConnectionSlot> slot)> accept;
};
using Decide = std::function<void(UpgradeDecision)>;  // callable from any thread, once
using UpgradeHandler = std::function<void(HttpRequest&& parsed, Decide decide)>;
// Runs work off the io threads (the server's blocking pool); empty: run it in place (tests).
using Offload = std::function<void(std::function<void()>)>;

// The plain request of a parsed Beast message (method, decoded path and query, lower-case
// headers; not the body): the answer that refuses it (400 for a malformed escape or a path or
// query that is not UTF-8 once decoded), or nothing when `out` is ready.
std::optional<HttpResponse> read_request_head(const UpgradeRequest& msg, HttpRequest& out);

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // `stream`: a plain or TLS stream (the TLS handshake not yet done) on the accepted socket.
  HttpSession(ServerStream&& stream, const ServerConfig& config, const RequestHandler& handler,
              const UpgradeHandler& upgrade, const Offload& offload, std::shared_ptr<ConnectionSlot> slot,
              bool over_limit);
  void run();

 private:
  void on_handshake(boost::beast::error_code ec);
  void do_read();
  void on_read_header(boost::beast::error_code ec, std::size_t);
  void on_read(boost::beast::error_code ec, std::size_t);
  void send(HttpResponse response, bool keep_alive);
  // A body in pieces: the header (chunked), then each piece made by offload_ and written as one
  // chunk before the next is made, then the last chunk.
  void send_chunked(HttpResponse response, bool keep_alive);
  void make_chunk(bool keep_alive);
  void write_chunk(std::string piece, bool more, bool keep_alive);
  void on_upgrade_decided(UpgradeDecision decision);
  void on_write(bool keep_alive, boost::beast::error_code ec, std::size_t);
  void do_close();
  void do_drain();

  ServerStream stream_;
  boost::beast::flat_buffer buffer_;
  const ServerConfig& config_;
  const RequestHandler& handler_;
  const UpgradeHandler& upgrade_;
  const Offload& offload_;
  std::shared_ptr<ConnectionSlot> slot_;
  bool over_limit_;
  bool head_ = false, keep_alive_ = false;  // of the request being answered
  std::optional<UpgradeRequest> upgrade_request_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // keeps the message alive during async_write
  struct Chunked;                   // the response being sent in pieces
  std::shared_ptr<Chunked> chunked_;
};

}  // namespace eelab::server
