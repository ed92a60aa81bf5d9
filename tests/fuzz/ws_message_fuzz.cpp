// libFuzzer target: an inbound WebSocket text message on /api/v1/runs/{id}/stream.
//
// The server's own handler of a message, server::handle_stream_message (what
// StreamService::on_message calls, less the socket), against a real, started, paced LiveSession
// (snake and ROV) on a local io_context: JSON parse, {"auth"}, {"action": pause|resume|stop|rate},
// {"inputs": {...}} -> LiveSession::control / set_rate / change_inputs -> api::parse_input_change,
// the replies written as text, the input events broadcast to a subscriber.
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
#include "server/stream_message.hpp"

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

RunSpec paced_spec(const char* robot) {
  // Paced very slowly, so the session stays live (a few steps per input) for the whole input.
  return api::parse_run_request_text(
      std::string(R"({"robot": ")") + robot +
      R"(", "realtime_factor": 0.01, "stop": {"max_time_s": 100}, "output": {"rate_hz": 20}})");
}

// A started session on its own io_context, kept across inputs (making one per input costs more
// than the input) and made again once it has ended or has taken 200 inputs.
struct Live {
  const RunSpec spec;
  const server::ServerConfig config;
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
    server::StreamClient client{true};  // no token configured: control messages are allowed
    server::handle_stream_message(live.config, live.session, client, text,
                                  [&](std::string r) { replies.push_back(std::move(r)); });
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
