#pragma once
// The HTTP/1.1 server on Boost.Beast: an acceptor on a few io threads, one strand per
// connection (server/http_session.hpp), a connection limit. Requests go to a RequestHandler;
// nothing slow runs on these threads (simulations run on the RunManager's workers).

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "server/http_message.hpp"
#include "server/http_session.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

class HttpServer {
 public:
  HttpServer(const ServerConfig& config, RequestHandler handler, UpgradeHandler upgrade = {});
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

  const ServerConfig& config_;
  RequestHandler handler_;
  UpgradeHandler upgrade_;
  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::vector<std::thread> threads_;
  std::shared_ptr<std::atomic<int>> connections_;
};

}  // namespace eelab::server
