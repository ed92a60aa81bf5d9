#pragma once
// GET /api/v1/runs/{id}/stream — the WebSocket stream of a run (docs/streaming.md).
// Query: rate_hz (1..240, default 30), fields (pose,links,joints,speed,power,energy), since
// (a state seq, to resume), encoding (json | msgpack). A running run streams live; a finished
// one replays its stored samples after `since` (if given) and sends its summary. The replay is
// made on demand, a few frames at a time as the client takes them (WsSession::Source), never
// all at once on an io thread.
// With a write token configured, control messages ({"action"}, {"inputs"}) need it: the upgrade
// request's "Authorization: Bearer <token>", or a message {"auth": "<token>"} first.

#include <atomic>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <optional>

#include "db/store.hpp"
#include "server/http_message.hpp"
#include "server/http_session.hpp"
#include "server/run_manager.hpp"
#include "server/run_watch.hpp"
#include "server/server_config.hpp"
#include "server/ws_session.hpp"

namespace eelab::server {

// Parses the stream query; a problem (422) when a parameter is invalid.
std::optional<api::Problem> parse_stream_options(const HttpRequest& req, StreamOptions& out);

class StreamService {
 public:
  // `watch`: the streams of runs this process does not run (a worker's, another server's) wait
  // on it: hello with the stored status, a {"type":"status"} frame at each change, the summary
  // at the end. Without one such a run that has not ended is refused (409, Retry-After).
  StreamService(db::Store& store, RunManager& manager, const ServerConfig& config, WsLimits limits = {},
                RunWatch* watch = nullptr);
  // Decides an upgrade request (reads the store: call it off the io thread); the accept part
  // of the decision runs on the connection's strand (HttpSession).
  UpgradeDecision decide(HttpRequest& parsed);
  // Open WebSocket stream connections now.
  std::size_t clients() const { return static_cast<std::size_t>(clients_->load()); }

 private:
  void on_message(const std::string& run_id, const std::shared_ptr<WsSession>& ws, const std::string& text);
  // The replay of a finished run: hello, the stored samples after `since`, the summary.
  // The summary frame of a finished run.
  static nlohmann::json summary_frame(const db::RunRecord& rec);
  static WsSession::Source replay_source(db::RunRecord rec, std::shared_ptr<const db::SampleTable> samples,
                                         const StreamOptions& options);

  // `slot`, held by a session, counting it in clients() while it lives.
  std::shared_ptr<void> counted(std::shared_ptr<ConnectionSlot> slot);

  std::shared_ptr<std::atomic<long>> clients_ = std::make_shared<std::atomic<long>>(0);
  db::Store& store_;
  RunManager& manager_;
  const ServerConfig& config_;
  WsLimits limits_;
  RunWatch* watch_ = nullptr;
};

}  // namespace eelab::server
