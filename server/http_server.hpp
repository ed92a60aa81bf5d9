#pragma once
// The HTTP/1.1 server on Boost.Beast: an acceptor on a few io threads, one strand per
// connection (server/http_session.hpp), a connection limit. Requests go to a RequestHandler;
// nothing slow runs on these threads (simulations run on the RunManager's workers, handlers that
// wait on the blocking pool). Accept errors such as EMFILE back off for a moment instead of
// spinning; the process raises RLIMIT_NOFILE at start (raise_open_file_limit). With a TLS
// context (server/tls_context.hpp) every connection is HTTPS/WSS, without one plain.

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "server/http_message.hpp"
#include "server/http_session.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

// Raises the soft limit of open files to the hard limit; returns the new soft limit.
long raise_open_file_limit();

class HttpServer {
 public:
  // `offload` runs work off the io threads (the pieces of a chunked body); empty: in place.
  // `tls`: serve HTTPS and WSS with it; null: plain HTTP and WS.
  HttpServer(const ServerConfig& config, RequestHandler handler, UpgradeHandler upgrade = {}, Offload offload = {},
             std::shared_ptr<boost::asio::ssl::context> tls = nullptr);
  ~HttpServer();

  // Binds and starts listening; returns the bound port (useful with port 0).
  unsigned short listen();
  // Runs the io threads until stop().
  void start();
  // Stops accepting and closes the io context (open connections are dropped).
  void stop();
  void join();
  boost::asio::io_context& io() { return ioc_; }

 private:
  void do_accept();
  void accept_later();  // after an accept error (EMFILE, ENFILE, ENOBUFS): retry in 100 ms

  const ServerConfig& config_;
  RequestHandler handler_;
  UpgradeHandler upgrade_;
  Offload offload_;
  std::shared_ptr<boost::asio::ssl::context> tls_;
  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer accept_timer_;
  std::vector<std::thread> threads_;
  std::shared_ptr<std::atomic<int>> connections_;
};

}  // namespace eelab::server
