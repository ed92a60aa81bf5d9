// libFuzzer target: raw HTTP bytes through the path a connection takes, without a socket.
// Beast's request_parser (with the server's header and body limits) -> server::read_request_head
// (as HttpSession) -> the Host and Origin checks -> check_auth -> the real Router with the real
// RunService, SweepService, meta routes and fallback over a temporary SQLite store, assembled
// as cli/serve_command.cpp does. WebSocket upgrades go to StreamService::decide (its refusals
// are checked; an accepted upgrade is run on an unconnected plain stream and fails on it). The literal "@RUN@"
// in the input is replaced by the id of a completed run made at start-up, so the fuzzer can
// reach the per-run routes. A finding: an exception escaping what the server would call, a
// 500, or a sanitizer report (a 503 from a full queue or a busy store is allowed).
#include <boost/asio/io_context.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "db/sqlite_store.hpp"
#include "fuzz_util.hpp"
#include "server/auth.hpp"
#include "server/http_session.hpp"
#include "server/meta_handlers.hpp"
#include "server/origin_check.hpp"
#include "server/router.hpp"
#include "server/run_manager.hpp"
#include "server/run_service.hpp"
#include "server/server_config.hpp"
#include "server/static_files.hpp"
#include "server/stream_service.hpp"
#include "server/sweep_service.hpp"

using namespace eelab;
namespace http = boost::beast::http;

namespace {

// Built once and never destroyed: worker and sweep threads may still run when libFuzzer exits.
struct Server {
  server::ServerConfig config;
  db::SqliteStore store;
  server::RunService runs;
  server::RunManager manager;
  server::StreamService streams;
  server::SweepService sweeps;
  server::StaticFiles statics;
  server::Router router;
  std::string run_id;

  static server::ServerConfig make_config(const std::string& dir) {
    server::ServerConfig c;
    c.db_path = dir + "/fuzz.db";
    c.workers = 1;
    c.max_queued = 4;
    c.max_sessions = 2;
    c.max_sweeps = 1;
    c.max_pending_sweeps = 2;
    c.web_root = EELAB_SOURCE_DIR "/web";
    return c;
  }
  explicit Server(const std::string& dir)
      : config(make_config(dir)), store(db::SqliteStore::open(config.db_path)), runs(store, config),
        manager(config.workers, config.max_queued, runs.callbacks(), {}, config.max_sessions),
        streams(store, manager, config), sweeps(store, config), statics(config.web_root) {
    runs.attach(manager);
    server::add_meta_routes(router, [this] {
      return server::HealthInfo{manager.queued(), manager.running(), config.workers};
    });
    runs.add_routes(router);
    sweeps.add_routes(router);
    router.fallback([this](server::HttpRequest& req) {
      if (req.path.rfind("/api/", 0) == 0)
        return server::problem_response(404, "Not found", "no resource at " + req.path);
      return statics.serve(req);
    });
  }
  // As serve_command.cpp's request handler.
  server::HttpResponse handle(server::HttpRequest& req) {
    if (auto refused = server::check_host(config, req)) return *refused;
    if (auto refused = server::check_origin(config, req, false)) return *refused;
    if (auto denied = server::check_auth(config, req)) return *denied;
    try {
      return router.dispatch(req);
    } catch (...) {
      return server::problem_for_current_exception();
    }
  }
};

Server* g_server = nullptr;

void make_completed_run() {
  server::HttpRequest req;
  req.method = "POST";
  req.path = "/api/v1/runs";
  req.headers["content-type"] = "application/json";
  req.body =
      R"({"robot": "snake", "snake": {"links": 3}, "stop": {"distance_m": 0.05, "max_time_s": 2}, "output": {"rate_hz": 20}})";
  const auto res = g_server->handle(req);
  const auto doc = nlohmann::json::parse(res.body, nullptr, false);
  if (res.status / 100 != 2 || !doc.is_object() || !doc.contains("id"))
    fuzz::finding("setup: POST /api/v1/runs answered " + res.body);
  g_server->run_id = doc["id"].get<std::string>();
  for (int i = 0; i < 600; ++i) {  // at most 60 s
    const auto rec = g_server->store.get_run(g_server->run_id);
    if (rec && db::is_terminal(rec->status)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  fuzz::finding("setup: the run did not finish in 60 s");
}

void check_response(server::HttpResponse r, const std::string& what) {
  if (r.status < 100 || r.status > 599 || r.status == 500 || (r.status > 503 && r.status < 600))
    fuzz::finding(what + " answered " + std::to_string(r.status) + ": " + r.body);
  // As HttpSession::send writes it (a body in pieces: every piece made).
  http::response<http::string_body> res;
  res.version(11);
  res.result(static_cast<http::status>(r.status));
  res.set(http::field::content_type, r.content_type);
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.body() = server::whole_body(r);
  res.prepare_payload();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char tmpl[] = "/tmp/eelab-fuzz-http-XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) fuzz::finding("mkdtemp failed");
  g_server = new Server(dir);
  make_completed_run();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string raw(reinterpret_cast<const char*>(data), size);
  for (std::size_t at = raw.find("@RUN@"); at != std::string::npos; at = raw.find("@RUN@", at + 1))
    raw.replace(at, 5, g_server->run_id);

  http::request_parser<http::string_body> parser;
  parser.body_limit(g_server->config.body_limit);
  parser.header_limit(16 * 1024);
  boost::beast::error_code ec;
  std::size_t used = 0;
  while (!ec && !parser.is_done() && used < raw.size()) {
    const std::size_t n = parser.put(boost::asio::buffer(raw.data() + used, raw.size() - used), ec);
    if (ec == http::error::need_more) ec = {};
    if (n == 0 && !ec) break;  // the parser wants more than there is
    used += n;
  }
  if (!ec && !parser.is_done() && parser.got_some()) parser.put_eof(ec);  // the client closes
  if (ec || !parser.is_done()) return 0;  // the server answers 400/413/431 without a handler

  auto& msg = parser.get();
  server::HttpRequest req;
  try {
    if (auto refused = server::read_request_head(msg, req)) {
      check_response(*refused, "the request head");
      return 0;
    }
    if (boost::beast::websocket::is_upgrade(msg)) {
      if (auto refused = server::check_host(g_server->config, req)) return check_response(*refused, "Host"), 0;
      if (auto refused = server::check_origin(g_server->config, req, true))
        return check_response(*refused, "Origin"), 0;
      server::UpgradeDecision d = g_server->streams.decide(req);
      if (d.refused) {
        check_response(*d.refused, "the WebSocket upgrade");
        return 0;
      }
      boost::asio::io_context io;
      server::ServerStream stream(boost::beast::tcp_stream{io});  // never connected
      d.accept(std::move(stream), std::move(msg), nullptr);
      io.run_for(std::chrono::milliseconds(50));  // the accepted session fails on the closed socket and ends
      return 0;
    }
    req.body = std::move(msg.body());
    check_response(g_server->handle(req), req.method + " " + req.path);
    if (!g_server->store.get_run(g_server->run_id)) make_completed_run();  // the input deleted it
  } catch (const std::exception& e) {
    fuzz::unexpected(e, std::string("the handler (the server would ") +
                            (boost::beast::websocket::is_upgrade(msg) ? "terminate" : "answer 500") + ")");
  }
  return 0;
}
