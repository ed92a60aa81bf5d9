#pragma once
// GET /api/v1/runs/{id}/stream — the WebSocket stream of a run (docs/streaming.md).
// Query: rate_hz (1..240, default 30), fields (pose,links,joints,speed,power,energy), since
// (a state seq, to resume), encoding (json | msgpack). A running run streams live; a finished
// one replays its stored samples after `since` (if given) and sends its summary.

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <optional>

#include "db/run_store.hpp"
#include "server/http_message.hpp"
#include "server/run_manager.hpp"
#include "server/server_config.hpp"
#include "server/ws_session.hpp"

namespace eelab::server {

// Parses the stream query; a problem (422) when a parameter is invalid.
std::optional<api::Problem> parse_stream_options(const HttpRequest& req, StreamOptions& out);

class StreamService {
 public:
  StreamService(db::RunStore& store, RunManager& manager, const ServerConfig& config, WsLimits limits = {});
  // The HttpSession upgrade hook.
  std::optional<HttpResponse> upgrade(boost::beast::tcp_stream& stream,
                                      boost::beast::http::request<boost::beast::http::string_body>& req,
                                      HttpRequest& parsed);

 private:
  void on_message(const std::string& run_id, const std::shared_ptr<WsSession>& ws, const std::string& text);
  void replay_finished(const db::RunRecord& rec, const std::shared_ptr<WsSession>& ws);

  db::RunStore& store_;
  RunManager& manager_;
  const ServerConfig& config_;
  WsLimits limits_;
};

}  // namespace eelab::server
