#include "server/http_server.hpp"

#include <sys/resource.h>

#include <boost/asio/strand.hpp>

#include "server/http_session.hpp"
#include "server/io_loop.hpp"

namespace eelab::server {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

HttpServer::HttpServer(const ServerConfig& config, RequestHandler handler, UpgradeHandler upgrade, Offload offload,
                       std::shared_ptr<asio::ssl::context> tls)
    : config_(config), handler_(std::move(handler)), upgrade_(std::move(upgrade)), offload_(std::move(offload)),
      tls_(std::move(tls)), ioc_(config.io_threads), acceptor_(asio::make_strand(ioc_)),
      accept_timer_(acceptor_.get_executor()), connections_(std::make_shared<std::atomic<int>>(0)) {}

HttpServer::~HttpServer() {
  stop();
  join();
}

unsigned short HttpServer::listen() {
  const auto addr = asio::ip::make_address(config_.host == "localhost" ? "127.0.0.1" : config_.host);
  tcp::endpoint ep(addr, config_.port);
  acceptor_.open(ep.protocol());
  acceptor_.set_option(asio::socket_base::reuse_address(true));
  acceptor_.bind(ep);
  acceptor_.listen(asio::socket_base::max_listen_connections);
  do_accept();
  return acceptor_.local_endpoint().port();
}

void HttpServer::do_accept() {
  acceptor_.async_accept(asio::make_strand(ioc_), [this](boost::system::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
    if (ec) return accept_later();
    const int n = connections_->fetch_add(1) + 1;
    // TLS writes the end of its handshake (TLS 1.3's session tickets) and the first answer as two
    // small segments: without TCP_NODELAY, Nagle holds the second until the client's delayed ACK
    // (40 ms on Linux) of the first.
    boost::system::error_code nodelay_ec;
    if (tls_) socket.set_option(tcp::no_delay(true), nodelay_ec);  // a failure costs only latency
    boost::beast::tcp_stream tcp(std::move(socket));
    std::make_shared<HttpSession>(tls_ ? ServerStream(std::move(tcp), *tls_) : ServerStream(std::move(tcp)), config_,
                                  handler_, upgrade_, offload_, std::make_shared<ConnectionSlot>(connections_),
                                  n > config_.max_connections)
        ->run();
    do_accept();
  });
}

void HttpServer::accept_later() {
  accept_timer_.expires_after(std::chrono::milliseconds(100));
  accept_timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec && acceptor_.is_open()) do_accept();
  });
}

long raise_open_file_limit() {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0) return -1;
  if (r.rlim_cur < r.rlim_max) {
    r.rlim_cur = r.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &r) != 0) getrlimit(RLIMIT_NOFILE, &r);
  }
  return static_cast<long>(r.rlim_cur);
}

void HttpServer::start() {
  for (int i = 0; i < config_.io_threads; ++i) threads_.emplace_back([this] { run_io_loop(ioc_, "an io thread"); });
}

void HttpServer::stop() {
  asio::post(acceptor_.get_executor(), [this] {
    boost::system::error_code ec;
    acceptor_.close(ec);
  });
  ioc_.stop();
}

void HttpServer::join() {
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

}  // namespace eelab::server
