#include "server/http_session.hpp"

#include <array>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/version.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <iostream>

#include "api/json_text.hpp"

namespace eelab::server {

namespace beast = boost::beast;
namespace http = beast::http;

std::optional<HttpResponse> read_request_head(const UpgradeRequest& msg, HttpRequest& req) {
  req.method = std::string(msg.method_string());
  if (!parse_target(std::string(msg.target()), req.path, req.query))
    return problem_response(400, "Bad request", "malformed percent-encoding in the request target");
  if (!api::is_valid_utf8(req.path))
    return problem_response(400, "Bad request", "the request path is not valid UTF-8 after percent-decoding");
  for (const auto& [k, v] : req.query)
    if (!api::is_valid_utf8(k) || !api::is_valid_utf8(v))
      return problem_response(400, "Bad request", "a query parameter is not valid UTF-8 after percent-decoding");
  for (const auto& f : msg) {
    std::string name(f.name_string());
    for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    req.headers[name] = std::string(f.value());
  }
  return std::nullopt;
}

HttpSession::HttpSession(ServerStream&& stream, const ServerConfig& config, const RequestHandler& handler,
                         const UpgradeHandler& upgrade, const Offload& offload, std::shared_ptr<ConnectionSlot> slot,
                         bool over_limit)
    : stream_(std::move(stream)), config_(config), handler_(handler), upgrade_(upgrade), offload_(offload),
      slot_(std::move(slot)), over_limit_(over_limit) {}

namespace {

// The peer has gone, or its TLS records are broken (a truncated stream, garbage, plain HTTP to
// the TLS port): nothing to answer, close.
bool connection_gone(const beast::error_code& ec) {
  return ec == http::error::end_of_stream || ec == beast::error::timeout || ec == boost::asio::error::eof ||
         ec == boost::asio::error::connection_reset || ec == boost::asio::ssl::error::stream_truncated ||
         ec.category() == boost::asio::error::get_ssl_category();
}

}  // namespace

void HttpSession::run() {
  boost::asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
    if (!self->stream_.is_tls()) return self->do_read();
    self->stream_.tcp().expires_after(self->config_.header_timeout);
    self->stream_.async_handshake(beast::bind_front_handler(&HttpSession::on_handshake, self));
  });
}

void HttpSession::on_handshake(beast::error_code ec) {
  if (ec) return stream_.tcp().close();  // timeout, garbage, plain HTTP, a refused protocol version
  do_read();
}

void HttpSession::do_read() {
  head_ = false;
  parser_.emplace();
  parser_->body_limit(config_.body_limit);
  parser_->header_limit(16 * 1024);
  stream_.tcp().expires_after(config_.header_timeout);
  http::async_read_header(stream_, buffer_, *parser_,
                          beast::bind_front_handler(&HttpSession::on_read_header, shared_from_this()));
}

void HttpSession::on_read_header(beast::error_code ec, std::size_t) {
  if (connection_gone(ec)) return do_close();
  if (ec == http::error::header_limit)
    return send(problem_response(431, "Request header fields too large", "header limit is 16 KiB"), false);
  if (ec == http::error::body_limit)  // a declared Content-Length over the limit
    return send(problem_response(413, "Payload too large",
                                 "the body is over the limit of " + std::to_string(config_.body_limit) + " bytes"),
                false);
  if (ec)
    return send(problem_response(400, "Bad request", std::string("malformed HTTP request: ") + ec.message()), false);
  // A declared body over the limit is refused before it is read.
  if (auto len = parser_->content_length(); len && *len > config_.body_limit)
    return send(problem_response(413, "Payload too large",
                                 "body of " + std::to_string(*len) + " bytes is over the limit of " +
                                     std::to_string(config_.body_limit) + " bytes"),
                false);
  stream_.tcp().expires_after(config_.body_timeout);
  http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::body_limit)
    return send(problem_response(413, "Payload too large",
                                 "body is over the limit of " + std::to_string(config_.body_limit) + " bytes"),
                false);
  if (ec == beast::error::timeout)
    return send(problem_response(408, "Request timeout", "the body did not arrive in time"), false);
  if (connection_gone(ec)) return do_close();
  if (ec)
    return send(problem_response(400, "Bad request", std::string("malformed HTTP request: ") + ec.message()), false);

  auto& msg = parser_->get();
  const bool keep_alive = msg.keep_alive();
  if (over_limit_) {
    auto r = problem_response(503, "Too many connections", "the server's connection limit is reached; retry later");
    r.set_header("Retry-After", "1");
    return send(std::move(r), false);
  }
  HttpRequest req;
  if (auto refused = read_request_head(msg, req)) return send(std::move(*refused), keep_alive);
  head_ = req.method == "HEAD";
  keep_alive_ = keep_alive;
  auto self = shared_from_this();
  if (boost::beast::websocket::is_upgrade(msg) && upgrade_) {
    // Decided off the io thread (it reads the store); accepted back on the connection's strand.
    upgrade_request_.emplace(parser_->release());
    upgrade_(std::move(req), [self](UpgradeDecision d) {
      boost::asio::post(self->stream_.get_executor(),
                        [self, d = std::move(d)]() mutable { self->on_upgrade_decided(std::move(d)); });
    });
    return;
  }
  req.body = std::move(msg.body());
  handler_(std::move(req), [self](HttpResponse resp) {
    boost::asio::post(self->stream_.get_executor(),
                      [self, resp = std::move(resp)]() mutable { self->send(std::move(resp), self->keep_alive_); });
  });
}

void HttpSession::on_upgrade_decided(UpgradeDecision d) {
  if (d.refused || !d.accept) {
    upgrade_request_.reset();
    return send(d.refused ? std::move(*d.refused) : problem_response(404, "Not found", "no WebSocket endpoint here"),
                false);
  }
  UpgradeRequest req = std::move(*upgrade_request_);
  upgrade_request_.reset();
  d.accept(std::move(stream_), std::move(req), slot_);
}

void HttpSession::send(HttpResponse r, bool keep_alive) {
  if (r.chunks) return send_chunked(std::move(r), keep_alive);
  auto res = std::make_shared<http::response<http::string_body>>();
  res->version(11);
  res->result(static_cast<http::status>(r.status));
  res->set(http::field::server, "eelab");
  if (r.status != 304 && r.status != 204) res->set(http::field::content_type, r.content_type);
  for (const auto& [k, v] : r.headers) res->set(k, v);
  res->keep_alive(keep_alive);
  if (!head_) res->body() = std::move(r.body);
  if (r.status != 204 && r.status != 304) res->prepare_payload();  // 204/304 carry no Content-Length
  response_ = res;
  stream_.tcp().expires_after(config_.body_timeout);
  http::async_write(stream_, *res, beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), keep_alive));
}

struct HttpSession::Chunked {
  http::response<http::empty_body> header;
  std::optional<http::response_serializer<http::empty_body>> serializer;
  BodyChunks next;
  std::string piece;  // the piece being written
};

void HttpSession::send_chunked(HttpResponse r, bool keep_alive) {
  chunked_ = std::make_shared<Chunked>();
  auto& res = chunked_->header;
  res.version(11);
  res.result(static_cast<http::status>(r.status));
  res.set(http::field::server, "eelab");
  res.set(http::field::content_type, r.content_type);
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(keep_alive);
  res.chunked(true);
  chunked_->next = std::move(r.chunks);
  chunked_->serializer.emplace(res);
  stream_.tcp().expires_after(config_.body_timeout);
  http::async_write_header(stream_, *chunked_->serializer,
                           [self = shared_from_this(), keep_alive](beast::error_code ec, std::size_t n) {
                             if (ec) return self->do_close();
                             if (self->head_) {
                               self->chunked_.reset();
                               return self->on_write(keep_alive, ec, n);
                             }
                             self->make_chunk(keep_alive);
                           });
}

void HttpSession::make_chunk(bool keep_alive) {
  // Between two writes only this task touches chunked_ (no write is in flight).
  auto make = [self = shared_from_this(), keep_alive] {
    std::string piece;
    bool more = false;
    try {
      more = self->chunked_->next(piece);
    } catch (...) {  // the header is sent: all that is left is to cut the body short
      std::string what = "an unknown error";
      try {
        throw;
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      std::cerr << "eelab serve: a response body failed midway (" << what << "); closing the connection\n";
      return boost::asio::post(self->stream_.get_executor(), [self] { self->stream_.tcp().close(); });
    }
    boost::asio::post(self->stream_.get_executor(), [self, piece = std::move(piece), more, keep_alive]() mutable {
      self->write_chunk(std::move(piece), more, keep_alive);
    });
  };
  if (offload_) offload_(std::move(make));
  else make();
}

void HttpSession::write_chunk(std::string piece, bool more, bool keep_alive) {
  auto self = shared_from_this();
  auto last = [self, keep_alive] {
    self->stream_.tcp().expires_after(self->config_.body_timeout);
    boost::asio::async_write(self->stream_, http::make_chunk_last(),
                             [self, keep_alive](beast::error_code ec, std::size_t n) {
                               self->chunked_.reset();
                               self->on_write(keep_alive, ec, n);
                             });
  };
  if (piece.empty()) return more ? make_chunk(keep_alive) : last();
  chunked_->piece = std::move(piece);
  stream_.tcp().expires_after(config_.body_timeout);
  boost::asio::async_write(stream_, http::make_chunk(boost::asio::buffer(chunked_->piece)),
                           [self, more, keep_alive, last](beast::error_code ec, std::size_t) {
                             if (ec) return self->do_close();
                             if (more) return self->make_chunk(keep_alive);
                             last();
                           });
}

void HttpSession::on_write(bool keep_alive, beast::error_code ec, std::size_t) {
  response_.reset();
  if (ec) return do_close();
  if (!keep_alive) return do_close();
  do_read();
}

void HttpSession::do_close() {
  // TLS: close_notify, then a brief wait for the client's (no half-close and drain here: an error
  // answer sent before the whole body was read may be lost to a reset, as with a plain reset).
  if (stream_.is_tls()) {
    stream_.tcp().expires_after(std::chrono::seconds(1));
    return stream_.async_shutdown([self = shared_from_this()](beast::error_code) { self->stream_.tcp().close(); });
  }
  // Half-close, then read and discard what the client still sends (briefly), so that an error
  // answer sent before the whole request was read is not lost to a TCP reset.
  beast::error_code ec;
  stream_.tcp().socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
  if (ec) return stream_.tcp().close();
  stream_.tcp().expires_after(std::chrono::seconds(1));
  do_drain();
}

void HttpSession::do_drain() {
  auto buf = std::make_shared<std::array<char, 4096>>();
  stream_.async_read_some(boost::asio::buffer(*buf),
                          [self = shared_from_this(), buf](beast::error_code e, std::size_t) {
                            if (e) return self->stream_.tcp().close();  // EOF, timeout or reset: done
                            self->do_drain();
                          });
}

}  // namespace eelab::server
