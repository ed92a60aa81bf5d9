#pragma once
// One HTTP connection: read a request (header timeout, then body timeout and body limit), hand
// it to the handler, write the response, repeat while keep-alive. The do_x/on_x pairs run on
// the connection's strand.

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>

#include "server/http_message.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

using RequestHandler = std::function<HttpResponse(HttpRequest&)>;
// Takes over a connection that asks for a WebSocket upgrade; returns a response instead when
// it refuses (e.g. 404, 401), which the session then sends.
using UpgradeHandler = std::function<std::optional<HttpResponse>(
    boost::beast::tcp_stream& stream, boost::beast::http::request<boost::beast::http::string_body>& req,
    HttpRequest& parsed)>;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, const ServerConfig& config, const RequestHandler& handler,
              const UpgradeHandler& upgrade, std::shared_ptr<std::atomic<int>> connections, bool over_limit);
  ~HttpSession();
  void run();

 private:
  void do_read();
  void on_read_header(boost::beast::error_code ec, std::size_t);
  void on_read(boost::beast::error_code ec, std::size_t);
  void send(HttpResponse response, bool keep_alive);
  void on_write(bool keep_alive, boost::beast::error_code ec, std::size_t);
  void do_close();
  void do_drain();

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  const ServerConfig& config_;
  const RequestHandler& handler_;
  const UpgradeHandler& upgrade_;
  std::shared_ptr<std::atomic<int>> connections_;
  bool over_limit_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // keeps the message alive during async_write
};

}  // namespace eelab::server
