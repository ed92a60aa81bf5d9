#pragma once
// The byte stream of one connection: plain TCP, or TLS over TCP when the server has
// --tls-cert/--tls-key. One type for both, so HttpSession and WsSession (a
// websocket::stream<ServerStream>) have one code path: reads and writes go to whichever stream the
// connection has. tcp() is the TCP layer under both (timeouts, close); beast::get_lowest_layer
// reaches it too. handshake/shutdown are the TLS ones, and complete at once on plain TCP.
#include <boost/asio/async_result.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <utility>
#include <variant>

namespace eelab::server {

class ServerStream {
 public:
  using tls_stream = boost::beast::ssl_stream<boost::beast::tcp_stream>;
  using executor_type = boost::beast::tcp_stream::executor_type;

  explicit ServerStream(boost::beast::tcp_stream&& plain) : s_(std::in_place_index<0>, std::move(plain)) {}
  ServerStream(boost::beast::tcp_stream&& tcp, boost::asio::ssl::context& tls)
      : s_(std::in_place_index<1>, std::move(tcp), tls) {}

  bool is_tls() const { return s_.index() == 1; }
  boost::beast::tcp_stream& tcp() { return is_tls() ? std::get<1>(s_).next_layer() : std::get<0>(s_); }
  boost::beast::tcp_stream& next_layer() { return tcp(); }  // for beast::get_lowest_layer
  executor_type get_executor() { return tcp().get_executor(); }

  template <class MutableBuffers, class Token>
  auto async_read_some(const MutableBuffers& buffers, Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code, std::size_t)>(
        [this](auto handler, const MutableBuffers& b) {
          if (is_tls()) std::get<1>(s_).async_read_some(b, std::move(handler));
          else std::get<0>(s_).async_read_some(b, std::move(handler));
        },
        token, buffers);
  }

  template <class ConstBuffers, class Token>
  auto async_write_some(const ConstBuffers& buffers, Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code, std::size_t)>(
        [this](auto handler, const ConstBuffers& b) {
          if (is_tls()) std::get<1>(s_).async_write_some(b, std::move(handler));
          else std::get<0>(s_).async_write_some(b, std::move(handler));
        },
        token, buffers);
  }

  // The server side of the TLS handshake (plain TCP: done at once).
  template <class Token>
  auto async_handshake(Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code)>(
        [this](auto handler) {
          if (is_tls())
            return std::get<1>(s_).async_handshake(boost::asio::ssl::stream_base::server, std::move(handler));
          boost::asio::post(get_executor(), [h = std::move(handler)]() mutable { h(boost::system::error_code{}); });
        },
        token);
  }

  // TLS close_notify (plain TCP: done at once).
  template <class Token>
  auto async_shutdown(Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::system::error_code)>(
        [this](auto handler) {
          if (is_tls()) return std::get<1>(s_).async_shutdown(std::move(handler));
          boost::asio::post(get_executor(), [h = std::move(handler)]() mutable { h(boost::system::error_code{}); });
        },
        token);
  }

  // How websocket::stream<ServerStream> closes the connection after the close handshake.
  friend void teardown(boost::beast::role_type role, ServerStream& s, boost::system::error_code& ec) {
    using boost::beast::websocket::teardown;
    if (s.is_tls()) teardown(role, std::get<1>(s.s_), ec);
    else teardown(role, std::get<0>(s.s_), ec);
  }
  template <class Handler>
  friend void async_teardown(boost::beast::role_type role, ServerStream& s, Handler&& handler) {
    using boost::beast::websocket::async_teardown;
    if (s.is_tls()) async_teardown(role, std::get<1>(s.s_), std::forward<Handler>(handler));
    else async_teardown(role, std::get<0>(s.s_), std::forward<Handler>(handler));
  }

 private:
  std::variant<boost::beast::tcp_stream, tls_stream> s_;
};

}  // namespace eelab::server
