#include "server/stream_message.hpp"

#include <nlohmann/json.hpp>

#include "api/json_text.hpp"
#include "server/auth.hpp"

namespace eelab::server {

using nlohmann::json;

void handle_stream_message(const ServerConfig& config, const std::shared_ptr<LiveSession>& session,
                           StreamClient& client, const std::string& text,
                           const std::function<void(std::string)>& reply) {
  auto send = [&reply](const json& j) { reply(api::dump_json_text(j)); };
  api::JsonText parsed = api::parse_json_text(text);
  if (!parsed.ok()) {
    send(json{{"type", "error"}, {"detail", "messages must be JSON: " + parsed.error}});
    return;
  }
  json msg = std::move(parsed.value);
  if (msg.is_object() && msg.contains("auth")) {
    HttpRequest probe;
    probe.method = "POST";
    probe.headers["authorization"] =
        "Bearer " + (msg["auth"].is_string() ? msg["auth"].get<std::string>() : std::string());
    client.write_authorised = client.write_authorised || !check_auth(config, probe);
    send(json{{"type", "auth"}, {"ok", client.write_authorised}});
    return;
  }
  if (!client.write_authorised) {
    send(json{{"type", "error"},
              {"status", 401},
              {"detail",
               "control messages need the write token: connect with Authorization: Bearer <token>, "
               "or send {\"auth\": \"<token>\"} first"}});
    return;
  }
  if (!session) {
    send(json{{"type", "error"}, {"detail", "the run is not running"}});
    return;
  }
  if (msg.is_object() && msg.contains("action") && msg["action"].is_string()) {
    const std::string a = msg["action"];
    auto answer = [reply, a](std::string err) {
      reply(api::dump_json_text(json{{"type", "control"}, {"action", a}, {"ok", err.empty()}, {"detail", err}}));
    };
    if (a == "rate") {
      const json f = msg.value("realtime_factor", json(nullptr));
      if (!f.is_number() || !(f.get<double>() > 0 && f.get<double>() <= 1000)) {
        send(json{{"type", "error"}, {"detail", "rate needs 0 < realtime_factor <= 1000"}, {"value", f}});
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
      send(json{{"type", "error"}, {"detail", "action must be pause, resume, stop or rate"}, {"value", a}});
      return;
    }
    session->control(action, answer);
  } else if (msg.is_object() && msg.contains("inputs")) {
    session->change_inputs(msg["inputs"],
                           [reply](json /*event: streamed to every subscriber*/, std::optional<api::Problem> p) {
                             if (p) reply(api::dump_json_text(json{{"type", "error"}, {"problem", p->to_json()}}));
                           });
  } else {
    send(json{{"type", "error"}, {"detail", "expected {\"action\": ...} or {\"inputs\": {...}}"}});
  }
}

}  // namespace eelab::server
