#include "server/run_service.hpp"

#include <algorithm>
#include <cstdio>
#include <future>
#include <set>

#include "api/json_writer.hpp"
#include "api/presets.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "api/version.hpp"
#include "server/run_export.hpp"
#include "server/run_recorder.hpp"
#include "server/run_summary.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {

json version_document(const std::string& v) {
  const auto plus = v.find('+');
  return {{"release", v.substr(0, plus)}, {"commit", plus == std::string::npos ? "unknown" : v.substr(plus + 1)}};
}

HttpResponse invalid(const std::string& field, const json& value, const std::string& limit) {
  api::Problem p = api::invalid_fields({{field, value, limit}});
  p.title = "Invalid parameters";
  return problem_response(p);
}

std::vector<std::pair<std::string, std::string>> query_pairs(const HttpRequest& req,
                                                             const std::set<std::string>& skip = {}) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [k, v] : req.query)
    if (!skip.count(k)) out.emplace_back(k, v);
  return out;
}

// The list query of a request; its robot must be a registered one (the store keeps any name).
db::RunQuery run_query(const HttpRequest& req, const std::set<std::string>& skip = {}) {
  db::RunQuery q = db::parse_run_query(query_pairs(req, skip));
  if (q.robot && !api::find_robot(*q.robot)) throw db::QueryError("robot", *q.robot, "one of " + api::preset_list());
  return q;
}

// 503 when the run queue is full; 429 when too many paced sessions run at once.
HttpResponse busy(bool paced) {
  auto r = paced
               ? problem_response(429, "Too many live sessions",
                                  "the server runs its maximum of paced sessions; retry later",
                                  "/problems/too-many-sessions")
               : problem_response(503, "Run queue full", "the run queue is full; retry later", "/problems/queue-full");
  r.set_header("Retry-After", "2");
  return r;
}

}  // namespace

HttpResponse problem_for_current_exception() {
  try {
    throw;
  } catch (const api::ProblemError& e) {
    return problem_response(e.problem());
  } catch (const db::InputError& e) {
    api::Problem p = api::invalid_fields({{e.field(), e.value(), e.limit()}});
    p.title = "Invalid parameters";
    return problem_response(p);
  } catch (const db::NotFoundError& e) {
    return problem_response(404, "Not found", "no " + e.kind() + " with id \"" + e.id() + "\"");
  } catch (const db::ConflictError& e) {
    return problem_response(409, "Conflict", e.what());
  } catch (const db::DatabaseError& e) {  // the store cannot take it now: nothing was written
    auto r = problem_response(503, e.busy() ? "Database busy" : "Database unavailable", e.cause() + ": " + e.what());
    r.set_header("Retry-After", e.busy() ? "1" : "5");
    return r;
  }
}

// Finished runs' documents change only by PATCH or DELETE, which this service sees when it is the
// store's only writer (SQLite: one process per file). A PostgreSQL store is shared: another front
// end may PATCH or DELETE a run, so its documents are read every time. A store without a
// list_version() is such a shared one (db/store.hpp).
RunService::RunService(db::Store& store, const ServerConfig& config)
    : store_(store), config_(config), cache_documents_(store.list_version().has_value()),
      pages_(static_cast<std::size_t>(config.list_cache_mb) << 20) {}

RunCallbacks RunService::callbacks() {
  RunCallbacks cb;
  cb.on_start = [this](const std::string& id) {
    try {
      store_.mark_running(id).get();
    } catch (const std::exception& e) {  // the run goes on; it reads queued until its end is recorded
      std::fprintf(stderr, "eelab serve: run %s: its start was not recorded: %s\n", id.c_str(), e.what());
    }
  };
  cb.on_finish = [this](const std::string& id, const RunSpec& spec, const RunResult& result) {
    db::FinishRun f = finished_run(spec, result);
    const auto t0 = std::chrono::steady_clock::now();
    const db::RunState stored = record_finish(store_, id, std::move(f));  // durable before the run reads as finished
    metrics_.store_write_seconds.observe(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    metrics_.run_wall_seconds.observe(result.wall_time_s);
    metrics_.run_simulated_seconds.observe(result.time_s);
    metrics_.count_finished(db::to_string(stored));
  };
  cb.on_cancel_queued = [this](const std::string& id) {
    db::FinishRun f;
    f.status = db::RunState::cancelled;
    f.message = "cancelled before it started";
    metrics_.count_finished(db::to_string(record_finish(store_, id, std::move(f))));
  };
  return cb;
}

void RunService::add_routes(Router& r) {
  r.add("POST", "/api/v1/runs", [this](HttpRequest& q) { return create(q); });
  r.add("GET", "/api/v1/runs", [this](HttpRequest& q) { return list(q); });
  r.add("GET", "/api/v1/runs/export", [this](HttpRequest& q) { return export_runs(q); });
  r.add("GET", "/api/v1/runs/{id}", [this](HttpRequest& q) { return get(q); });
  r.add("PATCH", "/api/v1/runs/{id}", [this](HttpRequest& q) { return patch(q); });
  r.add("DELETE", "/api/v1/runs/{id}", [this](HttpRequest& q) { return remove(q); });
  r.add("GET", "/api/v1/runs/{id}/samples", [this](HttpRequest& q) { return samples(q); });
  r.add("POST", "/api/v1/runs/{id}/control", [this](HttpRequest& q) { return control(q); });
  r.add("PATCH", "/api/v1/runs/{id}/inputs", [this](HttpRequest& q) { return inputs(q); });
  r.add("GET", "/api/v1/runs/{id}/stream", [](HttpRequest& q) { return upgrade_required(q); });
}

json RunService::run_document(const db::RunRecord& rec) const {
  json doc = {{"id", rec.id},
              {"status", db::to_string(rec.status)},
              {"robot", rec.robot},
              {"created_at", rec.created_at},
              {"started_at", json_or_null(rec.started_at)},
              {"finished_at", json_or_null(rec.finished_at)},
              {"request", json::parse(rec.request_json)},
              {"normalized_request", json::parse(rec.normalized_request_json)},
              {"request_hash", rec.request_hash},
              {"version", version_document(rec.version)},
              {"result", rec.result_json && !rec.result_json->empty() ? json::parse(*rec.result_json) : json(nullptr)},
              {"message", rec.message.empty() ? json(nullptr) : json(rec.message)},
              {"sweep_id", json_or_null(rec.sweep_id)},
              {"tags", rec.tags},
              {"note", rec.note},
              {"links", {{"self", "/api/v1/runs/" + rec.id}, {"samples", "/api/v1/runs/" + rec.id + "/samples"}}}};
  if (rec.status == db::RunState::running && manager_) {
    if (auto p = manager_->progress(rec.id))
      doc["progress"] = {{"sim_time_s", p->sim_time_s},
                         {"distance_m", p->distance_m},
                         {"energy_j", p->energy_j},
                         {"behind_s", p->behind_s},
                         {"paused", p->paused}};
  }
  return doc;
}

HttpResponse RunService::create(HttpRequest& req) {
  json body;
  if (auto refused = read_json_body(req, body)) return *refused;
  const RunSpec spec = api::parse_run_request(body);  // ProblemError → 422
  const bool front_end = config_.workers == 0;        // `eelab worker` processes run the runs
  if (front_end && spec.realtime_factor)
    return problem_response(409, "No live sessions here",
                            "this server is a front end (--workers 0): its runs go to `eelab worker` processes, and a "
                            "paced live session (realtime_factor) runs on a server with workers",
                            "/problems/no-workers");
  if (!front_end && spec.realtime_factor ? manager_->paced_running() >= static_cast<std::size_t>(config_.max_sessions)
                                         : manager_->queued() >= static_cast<std::size_t>(config_.max_queued))
    return busy(spec.realtime_factor.has_value());
  db::NewRun nr;
  nr.request_json = body.dump();
  nr.normalized_request_json = api::normalized_request(spec).dump();
  nr.request_hash = api::request_hash(spec);
  nr.version = api::version_string();
  nr.for_workers = front_end;
  const std::string key = req.header("idempotency-key");
  if (!key.empty()) {
    if (key.size() > 200) return invalid("Idempotency-Key", key.substr(0, 40) + "...", "at most 200 characters");
    nr.idempotency_key = key;
  }
  db::RunRecord rec;
  try {
    rec = store_.create_run(std::move(nr));
  } catch (const db::IdempotencyConflict& e) {
    if (e.existing().request_hash != api::request_hash(spec))
      return problem_response(409, "Idempotency-Key reused",
                              "the key \"" + key + "\" was used for a different request (run " + e.existing().id + ")",
                              "/problems/idempotency-conflict");
    auto existing = store_.get_run(e.existing().id);
    return json_response(200, run_document(existing ? *existing : e.existing()));
  }
  if (front_end) {  // queued in the shared store until a worker claims it
    auto resp = json_response(201, run_document(rec));
    resp.set_header("Location", "/api/v1/runs/" + rec.id);
    return resp;
  }
  if (const SubmitResult sr = manager_->submit(rec.id, spec); sr != SubmitResult::accepted) {
    db::FinishRun f;
    f.status = db::RunState::cancelled;
    f.message = "not started: the server was busy or stopping";
    record_finish(store_, rec.id, std::move(f));
    return busy(sr == SubmitResult::too_many_paced);
  }
  auto resp = json_response(201, run_document(rec));
  resp.set_header("Location", "/api/v1/runs/" + rec.id);
  return resp;
}

HttpResponse RunService::get(HttpRequest& req) {
  const std::string& id = req.params["id"];
  HttpResponse resp;
  resp.set_header("Cache-Control", "no-cache");
  // A finished run's document changes only by PATCH or DELETE: serve it from the cache.
  if (cache_documents_) {
    std::lock_guard lock(cache_mutex_);
    if (auto it = doc_cache_.find(id); it != doc_cache_.end()) {
      resp.body = it->second;
      return resp;
    }
  }
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");
  resp.body = run_document(*rec).dump();
  if (cache_documents_ && db::is_terminal(rec->status)) {
    std::lock_guard lock(cache_mutex_);
    if (doc_cache_.size() >= kDocCacheEntries) doc_cache_.clear();  // bounded; refills on demand
    doc_cache_.emplace(id, resp.body);
  }
  return resp;
}

void RunService::forget(const std::string& id) {
  std::lock_guard lock(cache_mutex_);
  doc_cache_.erase(id);
}

HttpResponse RunService::list(HttpRequest& req) {
  const db::RunQuery q = run_query(req);
  HttpResponse resp;
  // A page is kept while the store has not changed (server/list_page_cache.hpp); the version is
  // taken before the page is read.
  const std::optional<std::uint64_t> version =
      config_.list_cache_mb > 0 ? store_.list_version() : std::optional<std::uint64_t>();
  const std::string key = version ? ListPageCache::key_of(req.query) : std::string();
  if (version) {
    if (auto body = pages_.find(key, *version)) {
      metrics_.list_pages_cached.fetch_add(1, std::memory_order_relaxed);
      resp.body = std::move(*body);
      return resp;
    }
  }
  const db::RunPage page = store_.list_runs(q);
  metrics_.list_pages_read.fetch_add(1, std::memory_order_relaxed);
  // Written as text (server/run_summary.hpp): the same bytes as dumping the tree, a fraction of
  // the time. Keys in dump()'s order.
  resp.body.reserve(700 * page.items.size() + 100);
  api::JsonWriter w(resp.body);
  w.begin_object();
  w.key("items");
  w.begin_array();
  for (const auto& r : page.items) write_summary(w, r);
  w.end_array();
  w.key("limit");
  w.value(static_cast<std::int64_t>(q.limit));
  w.key("next_cursor");
  w.value(page.next_cursor);
  w.key("total");
  w.value(static_cast<std::int64_t>(page.total));
  w.end_object();
  const bool settled = std::all_of(page.items.begin(), page.items.end(),
                                   [](const db::RunRecord& r) { return db::is_terminal(r.status); });
  if (version && settled) pages_.put(key, *version, resp.body);
  return resp;
}

HttpResponse RunService::export_runs(HttpRequest& req) {
  const std::string format = req.query_value("format").value_or("csv");
  if (format != "csv" && format != "jsonl") return invalid("format", format, "one of \"csv\" \"jsonl\"");
  for (const char* k : {"limit", "cursor", "include"})
    if (req.query.count(k))
      return invalid(k, req.query.at(k), "not accepted by export (it returns every matching run)");
  db::RunQuery q = run_query(req, {"format"});
  q.limit = db::kMaxListLimit;
  q.include_documents = true;
  HttpResponse resp;
  if (format == "jsonl") {
    db::RunPage page = store_.list_runs(q);
    resp.content_type = "application/x-ndjson";
    resp.chunks = runs_jsonl_body(store_, std::move(q), std::move(page));
    return resp;
  }
  resp.content_type = "text/csv; charset=utf-8";
  resp.set_header("Content-Disposition", "attachment; filename=\"eelab-runs.csv\"");
  resp.chunks = runs_csv_body(store_, std::move(q));
  return resp;
}

HttpResponse RunService::patch(HttpRequest& req) {
  json body;
  if (auto refused = read_json_body(req, body)) return *refused;
  std::vector<api::FieldError> errors;
  db::RunPatch p;
  if (!body.is_object()) {
    errors.push_back({"", body, "the body must be a JSON object with \"tags\" and/or \"note\""});
  } else {
    if (body.empty()) errors.push_back({"", body, "give \"tags\" and/or \"note\""});
    for (auto it = body.begin(); it != body.end(); ++it) {
      if (it.key() == "tags") {
        if (!it->is_array()) {
          errors.push_back({"tags", *it, "an array of strings"});
          continue;
        }
        std::vector<std::string> tags;
        for (std::size_t i = 0; i < it->size(); ++i) {
          if (!(*it)[i].is_string()) errors.push_back({"tags[" + std::to_string(i) + "]", (*it)[i], "a string"});
          else tags.push_back((*it)[i].get<std::string>());
        }
        p.tags = tags;
      } else if (it.key() == "note") {
        if (!it->is_string()) errors.push_back({"note", *it, "a string"});
        else p.note = it->get<std::string>();
      } else {
        errors.push_back({it.key(), *it, "unknown field"});
      }
    }
  }
  if (!errors.empty()) {
    api::Problem prob = api::invalid_fields(std::move(errors));
    prob.title = "Invalid patch";
    return problem_response(prob);
  }
  forget(req.params["id"]);
  const db::RunRecord rec = store_.patch_run(req.params["id"], p);
  forget(req.params["id"]);
  return json_response(200, run_document(rec));
}

HttpResponse RunService::remove(HttpRequest& req) {
  const std::string id = req.params["id"];
  const std::string purge_text = req.query_value("purge").value_or("false");
  if (purge_text != "true" && purge_text != "false") return invalid("purge", purge_text, "\"true\" or \"false\"");
  const bool purge = purge_text == "true";
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");
  if (!db::is_terminal(rec->status)) {
    if (purge)
      return problem_response(
          409, "Run not finished",
          "run " + id + " is " + db::to_string(rec->status) + "; cancel it (DELETE without purge) first");
    if (!manager_->cancel(id)) {  // not in this process: a worker's run (or another server's) in a shared store
      db::FinishRun f;
      f.status = db::RunState::cancelled;
      f.message = "cancelled";
      record_finish(store_, id, std::move(f));
    }
    const auto now = store_.get_run(id);
    return json_response(200, run_document(now ? *now : *rec));
  }
  if (!purge)
    return problem_response(409, "Run already finished",
                            "run " + id + " is " + db::to_string(rec->status) + "; DELETE with ?purge=true deletes it");
  store_.delete_run(id);
  forget(id);
  HttpResponse r;
  r.status = 204;
  return r;
}

HttpResponse RunService::samples(HttpRequest& req) {
  const std::string id = req.params["id"];
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");
  std::string format = req.query_value("format").value_or("");
  if (!format.empty() && format != "json" && format != "csv")
    return invalid("format", format, "one of \"json\" \"csv\"");
  if (format.empty()) format = req.header("accept").find("text/csv") != std::string::npos ? "csv" : "json";
  std::size_t every = 1;
  if (auto e = req.query_value("every")) {
    char* end = nullptr;
    const long v = std::strtol(e->c_str(), &end, 10);
    if (e->empty() || *end || v < 1 || v > 1000000) return invalid("every", *e, "1 <= every <= 1000000, an integer");
    every = static_cast<std::size_t>(v);
  }
  if (!db::is_terminal(rec->status))
    return problem_response(409, "Run not finished",
                            "samples are stored when run " + id + " ends; it is " + db::to_string(rec->status));
  auto stored = store_.get_samples(id);
  auto table =
      std::make_shared<const db::SampleTable>(stored ? std::move(*stored) : db::SampleTable{api::sample_columns(), {}});
  HttpResponse resp;
  if (format == "csv") {
    resp.content_type = "text/csv; charset=utf-8";
    resp.chunks = table_csv_body(std::move(table), every);
  } else {
    resp.chunks = table_json_body(std::move(table), every);
  }
  return resp;
}

HttpResponse RunService::control(HttpRequest& req) {
  json body;
  if (auto refused = read_json_body(req, body)) return *refused;
  const json* action = body.is_object() && body.contains("action") ? &body["action"] : nullptr;
  if (!action || !action->is_string() ||
      (*action != "pause" && *action != "resume" && *action != "stop" && *action != "rate"))
    return invalid("action", action ? *action : json(nullptr), "one of \"pause\" \"resume\" \"stop\" \"rate\"");
  double rate = 0;
  if (*action == "rate") {  // {"action": "rate", "realtime_factor": x}: a paced session's speed
    const json* f = body.contains("realtime_factor") ? &body["realtime_factor"] : nullptr;
    if (!f || !f->is_number() || !(f->get<double>() > 0 && f->get<double>() <= 1000))
      return invalid("realtime_factor", f ? *f : json(nullptr), "0 < realtime_factor <= 1000, required for \"rate\"");
    rate = f->get<double>();
  }
  for (auto it = body.begin(); it != body.end(); ++it)
    if (it.key() != "action" && (it.key() != "realtime_factor" || *action != "rate"))
      return invalid(it.key(), *it, "unknown field");
  const std::string id = req.params["id"];
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");
  const std::string a = *action;
  auto session = manager_->session(id);
  if (!session) {
    if (rec->status == db::RunState::queued && a == "stop" && manager_->cancel(id)) {
      const auto now = store_.get_run(id);
      return json_response(200, run_document(now ? *now : *rec));
    }
    return problem_response(409, "Run not running", "run " + id + " is " + db::to_string(rec->status));
  }
  // The promise lives in shared state: a session that answers after the timeout below still
  // has somewhere to write.
  auto done = std::make_shared<std::promise<std::string>>();
  auto fut = done->get_future();
  auto answer = [done](std::string err) { done->set_value(std::move(err)); };
  if (a == "rate") session->set_rate(rate, answer);
  else
    session->control(a == "pause"    ? LiveSession::Action::pause
                     : a == "resume" ? LiveSession::Action::resume
                                     : LiveSession::Action::stop,
                     answer);
  if (fut.wait_for(std::chrono::seconds(10)) != std::future_status::ready)
    return problem_response(503, "Session busy", "the session did not answer in time");
  const std::string err = fut.get();
  if (!err.empty()) return problem_response(409, "Conflict", err);
  if (a == "stop") store_.flush();
  const auto now = store_.get_run(id);
  return json_response(200, run_document(now ? *now : *rec));
}

HttpResponse RunService::inputs(HttpRequest& req) {
  json body;
  if (auto refused = read_json_body(req, body)) return *refused;
  const std::string id = req.params["id"];
  const auto rec = store_.get_run(id);
  if (!rec) return problem_response(404, "Not found", "no run with id \"" + id + "\"");
  auto session = manager_->session(id);
  if (!session) return problem_response(409, "Run not running", "run " + id + " is " + db::to_string(rec->status));
  auto done = std::make_shared<std::promise<std::pair<json, std::optional<api::Problem>>>>();
  auto fut = done->get_future();
  session->change_inputs(body, [done](json ev, std::optional<api::Problem> p) {
    done->set_value({std::move(ev), std::move(p)});
  });
  if (fut.wait_for(std::chrono::seconds(10)) != std::future_status::ready)
    return problem_response(503, "Session busy", "the session did not answer in time");
  auto [event, problem] = fut.get();
  if (problem) return problem_response(*problem);
  return json_response(200, event);
}

}  // namespace eelab::server
