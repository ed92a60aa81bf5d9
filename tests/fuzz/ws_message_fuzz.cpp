// libFuzzer target: an inbound WebSocket text message on /api/v1/runs/{id}/stream.
//
// StreamService::on_message is private and WsSession needs a connected socket, so this target
// runs the same dispatch as StreamService::on_message (server/stream_service.cpp; keep the two
// in step) against a real, started, paced LiveSession (snake and ROV) on a local io_context:
// JSON parse, {"action": pause|resume|stop|rate}, {"inputs": {...}} -> LiveSession::control /
// set_rate / change_inputs -> api::parse_input_change, the replies written as text, the input
// events broadcast to a subscriber. The seam that would let the real code be fuzzed: a free
// function `handle_stream_message(LiveSession* session, const std::string& text,
// std::function<void(std::string)> reply)` that on_message calls.
// A finding: an exception escaping the dispatch or the session's strand (on the server that is
// std::terminate on an io or worker thread), or a sanitizer report. The sessions live across
// inputs (see Live): replay a crashing input alone to check it does not need the state before it.
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "api/run_request_json.hpp"
#include "fuzz_util.hpp"
#include "server/live_session.hpp"

using namespace eelab;
using nlohmann::json;
using server::LiveSession;

namespace {

struct Capture : server::Subscriber {
  std::vector<std::shared_ptr<const std::string>> frames;
  void deliver(std::shared_ptr<const std::string> bytes, bool, server::FrameKind) override {
    if (frames.size() < 64) frames.push_back(std::move(bytes));
  }
};

using Reply = std::function<void(std::string)>;

// The body of StreamService::on_message with `session` live and `reply` for ws->send_text.
void dispatch(const std::shared_ptr<LiveSession>& session, const std::string& text, const Reply& reply) {
  json msg;
  try {
    msg = json::parse(text);
  } catch (const json::parse_error&) {
    reply(json{{"type", "error"}, {"detail", "messages must be JSON"}}.dump());
    return;
  }
  if (msg.is_object() && msg.contains("action") && msg["action"].is_string()) {
    const std::string a = msg["action"];
    auto answer = [reply, a](std::string err) {
      reply(json{{"type", "control"}, {"action", a}, {"ok", err.empty()}, {"detail", err}}.dump());
    };
    if (a == "rate") {
      const json f = msg.value("realtime_factor", json(nullptr));
      if (!f.is_number() || !(f.get<double>() > 0 && f.get<double>() <= 1000)) {
        reply(json{{"type", "error"}, {"detail", "rate needs 0 < realtime_factor <= 1000"}, {"value", f}}.dump());
        return;
      }
      session->set_rate(f.get<double>(), answer);
      return;
    }
    LiveSession::Action action;
    if (a == "pause") action = LiveSession::Action::pause;
    else if (a == "resume") action = LiveSession::Action::resume;
    else if (a == "stop") action = LiveSession::Action::stop;
    else {
      reply(json{{"type", "error"}, {"detail", "action must be pause, resume, stop or rate"}, {"value", a}}.dump());
      return;
    }
    session->control(action, answer);
  } else if (msg.is_object() && msg.contains("inputs")) {
    session->change_inputs(msg["inputs"], [reply](json, std::optional<api::Problem> p) {
      if (p) reply(json{{"type", "error"}, {"problem", p->to_json()}}.dump());
    });
  } else {
    reply(json{{"type", "error"}, {"detail", "expected {\"action\": ...} or {\"inputs\": {...}}"}}.dump());
  }
}

RunSpec paced_spec(const char* robot) {
  // Paced very slowly, so the session stays live (a few steps per input) for the whole input.
  return api::parse_run_request_text(std::string(R"({"robot": ")") + robot +
                                     R"(", "realtime_factor": 0.01, "stop": {"max_time_s": 100}, "output": {"rate_hz": 20}})");
}

// A started session on its own io_context, kept across inputs (making one per input costs more
// than the input) and made again once it has ended or has taken 200 inputs.
struct Live {
  const RunSpec spec;
  boost::asio::io_context io;
  std::shared_ptr<LiveSession> session;
  std::shared_ptr<Capture> sub;
  int inputs = 0;

  explicit Live(RunSpec s) : spec(std::move(s)) { renew(); }
  void renew() {
    if (session) {
      session->control(LiveSession::Action::stop, [](std::string) {});
      poll();
    }
    session = std::make_shared<LiveSession>(io, "fuzz", spec, server::SessionLimits{}, nullptr, nullptr);
    sub = std::make_shared<Capture>();
    session->start();
    session->subscribe(sub);
    poll();
    inputs = 0;
  }
  void poll() {
    io.restart();
    io.poll();
  }
};

void run_one(Live& live, const std::string& text) {
  if (++live.inputs > 200 || live.session->hello()["status"] == "ended") live.renew();
  std::vector<std::string> replies;
  // The message twice: the second sees the state the first left (paused, new inputs, stopped).
  for (int i = 0; i < 2; ++i) {
    dispatch(live.session, text, [&](std::string r) { replies.push_back(std::move(r)); });
    live.poll();
  }
  (void)live.session->hello().dump();
  live.sub->frames.clear();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Live snake(paced_spec("snake"));
  static Live rov(paced_spec("rov"));
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    run_one(snake, text);
    run_one(rov, text);
  } catch (const std::exception& e) {
    fuzz::unexpected(e, "the message handler (the server would terminate)");
  }
  return 0;
}
