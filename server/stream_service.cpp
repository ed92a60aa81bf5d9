#include "server/stream_service.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "api/json_text.hpp"
#include "server/auth.hpp"
#include "server/router.hpp"
#include "server/stream_message.hpp"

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

StreamService::StreamService(db::Store& store, RunManager& manager, const ServerConfig& config, WsLimits limits,
                             RunWatch* watch)
    : store_(store), manager_(manager), config_(config), limits_(limits), watch_(watch) {}

std::shared_ptr<void> StreamService::counted(std::shared_ptr<ConnectionSlot> slot) {
  clients_->fetch_add(1);
  // The connection's slot, and one client less when the WebSocket session lets it go.
  return std::shared_ptr<void>(slot.get(), [slot, clients = clients_](void*) mutable {
    clients->fetch_sub(1);
    slot.reset();
  });
}

UpgradeDecision StreamService::decide(HttpRequest& parsed) {
  auto refuse = [](HttpResponse r) { return UpgradeDecision{std::move(r), {}}; };
  // Only /api/v1/runs/{id}/stream upgrades.
  const std::string prefix = "/api/v1/runs/", suffix = "/stream";
  const std::string& path = parsed.path;
  if (path.size() <= prefix.size() + suffix.size() || path.rfind(prefix, 0) != 0 ||
      path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0)
    return refuse(problem_response(404, "Not found", "no WebSocket endpoint at " + path));
  const std::string id = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
  if (id.find('/') != std::string::npos)
    return refuse(problem_response(404, "Not found", "no WebSocket endpoint at " + path));
  parsed.method = "GET";
  if (auto denied = check_auth(config_, parsed)) return refuse(*denied);
  HttpRequest as_write = parsed;  // may this connection send control actions?
  as_write.method = "POST";
  const bool write_authorised = !check_auth(config_, as_write);
  StreamOptions opts;
  if (auto p = parse_stream_options(parsed, opts)) return refuse(problem_response(*p));
  const auto rec = store_.get_run(id);
  if (!rec) return refuse(problem_response(404, "Not found", "no run with id \"" + id + "\""));

  auto live = manager_.session(id);
  if (!live && !db::is_terminal(rec->status) && watch_) {  // run elsewhere: wait on the store's events
    UpgradeDecision d;
    d.accept = [this, record = *rec, opts, limits = limits_](ServerStream&& stream, UpgradeRequest&& req,
                                                             std::shared_ptr<ConnectionSlot> slot) {
      auto ws = std::make_shared<WsSession>(std::move(stream), limits, counted(std::move(slot)));
      ws->options = opts;
      auto token = std::make_shared<std::shared_ptr<void>>();
      const bool mp = opts.msgpack;
      ws->run(
          std::move(req),
          [this, record, token, mp, rate = opts.rate_hz](std::shared_ptr<WsSession> self) {
            json hello = {{"type", "hello"},       {"run_id", record.id},
                          {"robot", record.robot}, {"status", db::to_string(record.status)},
                          {"last_seq", -1},        {"stream_rate_hz", rate}};
            if (record.summary.links) hello["links"] = *record.summary.links;
            self->push(encode_frame(hello, kAllFields, mp), mp, FrameKind::hello);
            std::weak_ptr<WsSession> weak = self;
            *token = watch_->watch(record.id, record.status, [weak, mp](const db::RunRecord& now) {
              auto ws = weak.lock();
              if (!ws) return;
              if (db::is_terminal(now.status)) {
                ws->deliver(encode_frame(summary_frame(now), kAllFields, mp), mp, FrameKind::summary);
              } else {
                json status = {{"type", "status"}, {"run_id", now.id}, {"status", db::to_string(now.status)}};
                ws->deliver(encode_frame(status, kAllFields, mp), mp, FrameKind::event);
              }
            });
          },
          [](std::shared_ptr<WsSession> self, const std::string&) {
            self->send_text(api::dump_json_text(
                json{{"type", "error"}, {"detail", "the run is not run by this server: no control here"}}));
          },
          [token](WsSession*) { token->reset(); });
    };
    return d;
  }
  if (!live && !db::is_terminal(rec->status)) {
    auto r = problem_response(
        409, "Run not started",
        "run " + id + " is " + db::to_string(rec->status) + " and not live yet; connect again in a moment");
    r.set_header("Retry-After", "1");
    return refuse(std::move(r));
  }
  UpgradeDecision d;
  const WsLimits limits = limits_;
  if (live) {
    std::weak_ptr<LiveSession> weak = live;
    d.accept = [this, id, live, weak, opts, limits, write_authorised](ServerStream&& stream, UpgradeRequest&& req,
                                                                      std::shared_ptr<ConnectionSlot> slot) {
      auto ws = std::make_shared<WsSession>(std::move(stream), limits, counted(std::move(slot)));
      ws->options = opts;
      ws->client.write_authorised = write_authorised;
      ws->run(
          std::move(req), [live](std::shared_ptr<WsSession> self) { live->subscribe(self); },
          [this, id](std::shared_ptr<WsSession> self, const std::string& text) { on_message(id, self, text); },
          [weak](WsSession* self) {
            if (auto s = weak.lock()) s->unsubscribe(self);
          });
    };
    return d;
  }
  std::shared_ptr<const db::SampleTable> samples;
  if (opts.since) {
    if (auto table = store_.get_samples(rec->id)) samples = std::make_shared<const db::SampleTable>(std::move(*table));
  }
  d.accept = [this, record = *rec, samples, opts, limits](ServerStream&& stream, UpgradeRequest&& req,
                                                          std::shared_ptr<ConnectionSlot> slot) {
    auto ws = std::make_shared<WsSession>(std::move(stream), limits, counted(std::move(slot)));
    ws->options = opts;
    ws->set_source(replay_source(record, samples, opts));
    ws->run(
        std::move(req), [](std::shared_ptr<WsSession>) {},
        [](std::shared_ptr<WsSession> self, const std::string&) {
          self->send_text(api::dump_json_text(json{{"type", "error"}, {"detail", "the run has ended"}}));
        },
        [](WsSession*) {});
  };
  return d;
}

WsSession::Source StreamService::replay_source(db::RunRecord rec, std::shared_ptr<const db::SampleTable> table,
                                               const StreamOptions& options) {
  // Stages: the hello, then the stored samples (row i is state seq i) in small batches, then
  // the summary. Each call makes at most kBatch frames.
  constexpr std::size_t kBatch = 32;
  const bool mp = options.msgpack;
  const unsigned fields = options.fields;
  std::size_t next = table && options.since ? static_cast<std::size_t>(std::max(0L, *options.since + 1)) : 0;
  bool hello_sent = false;
  return [rec = std::move(rec), table = std::move(table), mp, fields, next, hello_sent,
          rate = options.rate_hz](WsSession& ws) mutable {
    if (!hello_sent) {
      json hello = {{"type", "hello"},
                    {"run_id", rec.id},
                    {"robot", rec.robot},
                    {"status", "ended"},
                    {"last_seq", rec.sample_rows - 1},
                    {"stream_rate_hz", rate}};
      if (rec.summary.links) hello["links"] = *rec.summary.links;
      ws.push(encode_frame(hello, kAllFields, mp), mp, FrameKind::hello);
      hello_sent = true;
      return true;
    }
    if (table) {
      const std::size_t nc = table->columns.size(), nr = table->rows();
      for (std::size_t k = 0; k < kBatch && next < nr; ++k, ++next) {
        json f = {{"type", "state"}, {"seq", static_cast<long>(next)}, {"replayed", true}};
        for (std::size_t c = 0; c < nc; ++c) {
          const std::string& name = table->columns[c];
          f[name == "t_s" ? "t" : name] = table->values[next * nc + c];
        }
        ws.push(encode_frame(f, fields, mp), mp, FrameKind::state);
      }
      if (next < nr) return true;
    }
    ws.push(encode_frame(summary_frame(rec), kAllFields, mp), mp, FrameKind::summary);
    return false;
  };
}

json StreamService::summary_frame(const db::RunRecord& rec) {
  const api::JsonText result =
      rec.result_json && !rec.result_json->empty() ? api::parse_json_text(*rec.result_json) : api::JsonText{};
  return {{"type", "summary"}, {"run_id", rec.id}, {"status", db::to_string(rec.status)}, {"result", result.value}};
}

void StreamService::on_message(const std::string& run_id, const std::shared_ptr<WsSession>& ws,
                               const std::string& text) {
  handle_stream_message(config_, manager_.session(run_id), ws->client, text,
                        [ws](std::string reply) { ws->send_text(std::move(reply)); });
}

}  // namespace eelab::server
