#include "server/stream_service.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "server/auth.hpp"
#include "server/router.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {
bool parse_long(const std::string& s, long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s.c_str(), &end, 10);
  return !*end && !errno;
}
}  // namespace

std::optional<api::Problem> parse_stream_options(const HttpRequest& req, StreamOptions& o) {
  std::vector<api::FieldError> errors;
  for (const auto& [k, v] : req.query) {
    if (k == "rate_hz") {
      char* end = nullptr;
      const double r = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(r >= 1 && r <= 240)) errors.push_back({"rate_hz", v, "1 <= rate_hz <= 240"});
      else o.rate_hz = r;
    } else if (k == "fields") {
      unsigned mask = 0;
      std::stringstream ss(v);
      std::string f;
      bool ok = !v.empty();
      while (std::getline(ss, f, ',')) {
        if (f == "pose") mask |= kPose;
        else if (f == "links") mask |= kLinks;
        else if (f == "joints") mask |= kJoints;
        else if (f == "speed") mask |= kSpeed;
        else if (f == "power") mask |= kPower;
        else if (f == "energy") mask |= kEnergy;
        else ok = false;
      }
      if (!ok) errors.push_back({"fields", v, "a comma-separated list of pose, links, joints, speed, power, energy"});
      else o.fields = mask;
    } else if (k == "since") {
      long s = 0;
      if (!parse_long(v, s) || s < -1) errors.push_back({"since", v, "an integer >= -1 (a state seq)"});
      else o.since = s;
    } else if (k == "encoding") {
      if (v != "json" && v != "msgpack") errors.push_back({"encoding", v, "one of \"json\" \"msgpack\""});
      else o.msgpack = v == "msgpack";
    } else {
      errors.push_back({k, v, "unknown parameter (rate_hz, fields, since, encoding)"});
    }
  }
  if (errors.empty()) return std::nullopt;
  api::Problem p = api::invalid_fields(std::move(errors));
  p.title = "Invalid stream parameters";
  return p;
}

StreamService::StreamService(db::RunStore& store, RunManager& manager, const ServerConfig& config, WsLimits limits)
    : store_(store), manager_(manager), config_(config), limits_(limits) {}

std::optional<HttpResponse> StreamService::upgrade(boost::beast::tcp_stream& stream,
                                                   boost::beast::http::request<boost::beast::http::string_body>& req,
                                                   HttpRequest& parsed) {
  // Only /api/v1/runs/{id}/stream upgrades.
  const std::string prefix = "/api/v1/runs/", suffix = "/stream";
  const std::string& path = parsed.path;
  if (path.size() <= prefix.size() + suffix.size() || path.rfind(prefix, 0) != 0 ||
      path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0)
    return problem_response(404, "Not found", "no WebSocket endpoint at " + path);
  const std::string id = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
  if (id.find('/') != std::string::npos) return problem_response(404, "Not found", "no WebSocket endpoint at " + path);
  parsed.method = "GET";
  if (auto denied = check_auth(config_, parsed)) return denied;
  StreamOptions opts;
  if (auto p = parse_stream_options(parsed, opts)) return problem_response(*p);
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");

  auto ws = std::make_shared<WsSession>(std::move(stream), limits_);
  ws->options = opts;
  auto live = manager_.session(id);
  if (!live && !db::is_terminal(rec->status)) {
    auto r = problem_response(409, "Run not started", "run " + id + " is " + db::to_string(rec->status) +
                                                          " and not live yet; connect again in a moment");
    r.set_header("Retry-After", "1");
    return r;
  }
  if (live) {
    std::weak_ptr<LiveSession> weak = live;
    ws->run(
        std::move(req), [live](std::shared_ptr<WsSession> self) { live->subscribe(self); },
        [this, id](std::shared_ptr<WsSession> self, const std::string& text) { on_message(id, self, text); },
        [weak](WsSession* self) {
          if (auto s = weak.lock()) s->unsubscribe(self);
        });
  } else {
    const db::RunRecord record = *rec;
    ws->run(
        std::move(req), [this, record](std::shared_ptr<WsSession> self) { replay_finished(record, self); },
        [](std::shared_ptr<WsSession> self, const std::string&) {
          self->send_text(json{{"type", "error"}, {"detail", "the run has ended"}}.dump());
        },
        [](WsSession*) {});
  }
  return std::nullopt;
}

void StreamService::replay_finished(const db::RunRecord& rec, const std::shared_ptr<WsSession>& ws) {
  const bool mp = ws->options.msgpack;
  auto send = [&](const json& j, FrameKind kind, unsigned fields = kAllFields) {
    ws->deliver(encode_frame(j, fields, mp), mp, kind);
  };
  json hello = {{"type", "hello"},   {"run_id", rec.id},       {"robot", rec.robot},
                {"status", "ended"}, {"last_seq", rec.sample_rows - 1}, {"stream_rate_hz", ws->options.rate_hz}};
  if (rec.summary.links) hello["links"] = *rec.summary.links;
  send(hello, FrameKind::hello);
  if (ws->options.since) {
    // The stored samples are the run's state frames: row i is seq i.
    if (const auto table = store_.get_samples(rec.id)) {
      const std::size_t nc = table->columns.size(), nr = table->rows();
      for (std::size_t r = static_cast<std::size_t>(std::max(0L, *ws->options.since + 1)); r < nr; ++r) {
        json f = {{"type", "state"}, {"seq", static_cast<long>(r)}, {"replayed", true}};
        for (std::size_t c = 0; c < nc; ++c) {
          const std::string& name = table->columns[c];
          f[name == "t_s" ? "t" : name] = table->values[r * nc + c];
        }
        send(f, FrameKind::state, ws->options.fields);
      }
    }
  }
  json summary = {{"type", "summary"}, {"run_id", rec.id}, {"status", db::to_string(rec.status)},
                  {"result", rec.result_json && !rec.result_json->empty() ? json::parse(*rec.result_json) : json(nullptr)}};
  send(summary, FrameKind::summary);
}

void StreamService::on_message(const std::string& run_id, const std::shared_ptr<WsSession>& ws, const std::string& text) {
  json msg;
  try {
    msg = json::parse(text);
  } catch (const json::parse_error&) {
    ws->send_text(json{{"type", "error"}, {"detail", "messages must be JSON"}}.dump());
    return;
  }
  auto session = manager_.session(run_id);
  if (!session) {
    ws->send_text(json{{"type", "error"}, {"detail", "the run is not running"}}.dump());
    return;
  }
  if (msg.is_object() && msg.contains("action") && msg["action"].is_string()) {
    const std::string a = msg["action"];
    auto answer = [ws, a](std::string err) {
      ws->send_text(json{{"type", "control"}, {"action", a}, {"ok", err.empty()}, {"detail", err}}.dump());
    };
    if (a == "rate") {
      const json f = msg.value("realtime_factor", json(nullptr));
      if (!f.is_number() || !(f.get<double>() > 0 && f.get<double>() <= 1000)) {
        ws->send_text(json{{"type", "error"}, {"detail", "rate needs 0 < realtime_factor <= 1000"}, {"value", f}}.dump());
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
      ws->send_text(json{{"type", "error"}, {"detail", "action must be pause, resume, stop or rate"}, {"value", a}}.dump());
      return;
    }
    session->control(action, answer);
  } else if (msg.is_object() && msg.contains("inputs")) {
    session->change_inputs(msg["inputs"], [ws](json /*event: streamed to every subscriber*/, std::optional<api::Problem> p) {
      if (p) ws->send_text(json{{"type", "error"}, {"problem", p->to_json()}}.dump());
    });
  } else {
    ws->send_text(json{{"type", "error"}, {"detail", "expected {\"action\": ...} or {\"inputs\": {...}}"}}.dump());
  }
}

}  // namespace eelab::server
