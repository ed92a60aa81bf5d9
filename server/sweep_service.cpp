#include "server/sweep_service.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "api/field_reader.hpp"
#include "api/run_request_json.hpp"
#include "api/version.hpp"
#include "server/run_recorder.hpp"
#include "server/sweep_results.hpp"
#include "sweep/grid.hpp"
#include "sweep/paper.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {
constexpr std::size_t kMaxServerSweepPoints = 20'000;  // one sweep's runs, each stored

bool is_paper(const json& spec) { return spec.is_object() && spec.value("study", "") == "paper"; }

HttpResponse no_sweep(const std::string& id) {
  return problem_response(404, "Not found", "no sweep with id \"" + id + "\"");
}

// The grid a stored spec describes, as the sweep ran it.
std::vector<sweep::Point> grid_of(const json& spec) {
  if (is_paper(spec)) return sweep::paper::build_plan(sweep::paper::builtin_grids(), spec.value("quick", false)).points;
  return sweep::expand(sweep::parse_sweep_spec(spec));
}
}  // namespace

SweepService::SweepService(db::Store& store, const ServerConfig& config, CpuBudget* cpu)
    : cpu_(cpu), store_(store), config_(config), scheduler_(store, config) {}

sweep::Runner SweepService::runner() const {
  return [cpu = cpu_](const RunSpec& spec, const RunHooks& hooks) {
    CpuBudget::Slot slot(cpu);
    return simulate(spec, hooks);
  };
}

SweepService::~SweepService() { shutdown(); }

void SweepService::shutdown() { scheduler_.shutdown(); }

void SweepService::add_routes(Router& r) {
  r.add("POST", "/api/v1/sweeps", [this](HttpRequest& q) { return create(q); });
  r.add("POST", "/api/v1/paper", [this](HttpRequest& q) { return create_paper(q); });
  r.add("GET", "/api/v1/sweeps", [this](HttpRequest& q) { return list(q); });
  r.add("GET", "/api/v1/sweeps/{id}", [this](HttpRequest& q) { return get(q); });
  r.add("GET", "/api/v1/sweeps/{id}/results", [this](HttpRequest& q) { return results(q); });
  r.add("GET", "/api/v1/sweeps/{id}/report", [this](HttpRequest& q) { return report(q); });
  r.add("POST", "/api/v1/sweeps/{id}/resume", [this](HttpRequest& q) { return resume(q); });
  r.add("DELETE", "/api/v1/sweeps/{id}", [this](HttpRequest& q) { return cancel(q); });
}

json SweepService::document(const db::SweepRecord& rec) const {
  json spec = json::parse(rec.spec_json);
  json doc = {{"id", rec.id},
              {"status", db::to_string(rec.status)},
              {"created_at", rec.created_at},
              {"updated_at", rec.updated_at},
              {"total", rec.total},
              {"done", rec.done},
              {"failed", rec.failed},
              {"progress", rec.total > 0 ? double(rec.done) / double(rec.total) : 1.0},
              {"spec", spec},
              {"message", rec.message},
              {"runs", "/api/v1/runs?sweep_id=" + rec.id},
              {"results", "/api/v1/sweeps/" + rec.id + "/results"}};
  if (is_paper(spec)) doc["report"] = "/api/v1/sweeps/" + rec.id + "/report";
  if (const auto rate = scheduler_.rate(rec.id)) {
    doc["runs_per_s"] = rate->runs_per_s;
    const double eta = rate->eta_s;
    doc["eta_s"] = eta >= 0 ? json(eta) : json(nullptr);
  } else {
    doc["runs_per_s"] = nullptr;
    doc["eta_s"] = nullptr;
  }
  return doc;
}

void SweepService::store_row(const std::string& sweep_id, const sweep::Point& p, const sweep::Row& row) {
  db::NewRun nr;
  nr.request_json = api::normalized_request(*p.spec).dump();
  nr.normalized_request_json = nr.request_json;
  nr.request_hash = p.hash;
  nr.version = api::version_string();
  nr.sweep_id = sweep_id;
  const db::RunRecord run = store_.create_run(std::move(nr));
  store_.finish_run(run.id,
                    finished_run(stored_state(row.status), row.message, *p.spec, row.result ? &*row.result : nullptr));
  db::SweepUpdate u;
  u.done_add = 1;
  u.failed_add = sweep::row_failed(row.status) ? 1 : 0;
  store_.update_sweep(sweep_id, u);
}

HttpResponse SweepService::refusal_response(const SweepScheduler::Refusal& r, const std::string& id) const {
  using Kind = SweepScheduler::Refusal::Kind;
  switch (r.kind) {
    case Kind::stopping: return problem_response(503, "Stopping", "the server is stopping");
    case Kind::already_queued:
      return problem_response(409, "Sweep already queued", "sweep " + id + " is already queued or running");
    case Kind::no_thread: return problem_response(503, "Busy", "sweep " + id + " could not be started: " + r.reason);
    case Kind::too_many: break;
  }
  auto resp = problem_response(503, "Too many sweeps",
                               std::to_string(r.pending) + " sweeps are queued or running (at most " +
                                   std::to_string(config_.max_pending_sweeps) + ", --max-pending-sweeps)");
  resp.set_header("Retry-After", "10");
  return resp;
}

std::optional<HttpResponse> SweepService::admit() {
  if (auto refused = scheduler_.admit()) return refusal_response(*refused, "");
  return std::nullopt;
}

HttpResponse SweepService::start(const json& spec, std::size_t total, Work work) {
  if (auto refused = admit()) return *refused;
  db::NewSweep ns;
  ns.spec_json = spec.dump();
  ns.total = static_cast<std::int64_t>(total);
  ns.status = db::SweepState::queued;
  return launch(store_.create_sweep(std::move(ns)), std::move(work), std::nullopt);
}

HttpResponse SweepService::launch(const db::SweepRecord& rec, Work work, std::optional<db::SweepUpdate> requeue) {
  const std::string id = rec.id;
  const bool resumed = requeue.has_value();
  if (auto refused = scheduler_.launch(rec, std::move(work), std::move(requeue))) return refusal_response(*refused, id);
  store_.flush();
  const auto now = store_.get_sweep(id);
  auto resp = json_response(resumed ? 200 : 201, document(now ? *now : rec));
  if (!resumed) resp.set_header("Location", "/api/v1/sweeps/" + id);
  return resp;
}

SweepService::ProgressHook SweepService::progress_hook(Live& live) {
  return [&live](const sweep::Progress& pr) {
    live.runs_per_s = pr.runs_per_s;
    live.eta_s = pr.eta_s.value_or(-1.0);
  };
}

unsigned SweepService::jobs() const { return static_cast<unsigned>(std::max(1, config_.workers)); }

HttpResponse SweepService::create(HttpRequest& req) {
  if (!is_json_body(req)) return unsupported_media_type(req);
  const sweep::SweepSpec spec = sweep::parse_sweep_spec_text(req.body);  // ProblemError → 400/422
  if (spec.axes.empty()) {
    api::Problem p =
        api::invalid_fields({{"axes", json::array(), "at least one axis (POST /api/v1/runs runs a single request)"}});
    p.title = "Invalid sweep";
    p.type = "/problems/invalid-sweep";
    return problem_response(p);
  }
  std::vector<sweep::Point> points = sweep::expand(spec);
  if (points.size() > kMaxServerSweepPoints) {
    api::Problem p = api::invalid_fields({{"axes", static_cast<double>(points.size()),
                                           "at most " + std::to_string(kMaxServerSweepPoints) + " points per sweep"}});
    p.title = "Sweep too large";
    return problem_response(p);
  }
  sweep::require_valid(points);  // every point must be a valid run request (422 otherwise)
  const std::size_t total = points.size();
  std::vector<std::size_t> all(total);
  for (std::size_t i = 0; i < total; ++i) all[i] = i;
  return start(sweep::sweep_spec_json(spec), total, grid_work(std::move(points), std::move(all)));
}

SweepService::Work SweepService::grid_work(std::vector<sweep::Point> points, std::vector<std::size_t> todo) {
  return [this, points = std::move(points), todo = std::move(todo)](const std::string& id, Live& live) {
    std::vector<sweep::Point> subset;
    subset.reserve(todo.size());
    for (std::size_t i : todo) subset.push_back(points[i]);  // each keeps its grid index
    sweep::SweepOptions opt;
    opt.jobs = jobs();
    opt.runner = runner();
    opt.cancel = &live.cancel;
    opt.on_row = [&](const sweep::Row& row) { store_row(id, points[row.index], row); };
    opt.on_progress = progress_hook(live);
    return sweep::run_sweep(subset, opt).cancelled;
  };
}

std::optional<HttpResponse> SweepService::load_grid(const db::SweepRecord& rec,
                                                    std::vector<sweep::Point>& points) const {
  try {
    points = grid_of(json::parse(rec.spec_json));
  } catch (const std::exception& e) {
    return problem_response(409, "Grid not readable",
                            "sweep " + rec.id + " was stored with a spec this version cannot expand: " + e.what());
  }
  return std::nullopt;
}

HttpResponse SweepService::resume(HttpRequest& req) {
  // One resume at a time: a second one reads the state the first has left (queued, or its runs).
  std::lock_guard serial(resume_mutex_);
  const std::string id = req.params["id"];
  const auto rec = store_.get_sweep(id);
  if (!rec) return no_sweep(id);
  if (is_paper(json::parse(rec->spec_json)))
    return problem_response(
        409, "Not resumable",
        "sweep " + id +
            " is a paper study: its report needs every run of one go; start a new one (POST /api/v1/paper)");
  if (rec->status == db::SweepState::queued || rec->status == db::SweepState::running)
    return problem_response(409, "Sweep not stopped", "sweep " + id + " is " + db::to_string(rec->status));
  if (auto refused = admit()) return *refused;
  std::vector<sweep::Point> points;
  if (auto refused = load_grid(*rec, points)) return *refused;
  // Each stored outcome stands for one point with its request hash (in grid order, as the
  // results match them); the points left over run. The counts are set from what is stored.
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> stored;  // hash → (outcomes, failed ones)
  for (const db::RunRecord& r : sweep_runs(id))
    if (has_outcome(r.status)) {
      auto& [n, failed] = stored[r.request_hash];
      ++n;
      failed += r.status == db::RunState::diverged || r.status == db::RunState::failed;
    }
  std::vector<std::size_t> todo;
  db::SweepUpdate requeue;
  requeue.status = db::SweepState::queued;
  requeue.done = 0;
  requeue.failed = 0;
  requeue.message = "";
  for (const sweep::Point& p : points) {
    auto it = stored.find(p.hash);
    if (it == stored.end() || it->second.first == 0) {
      todo.push_back(p.index);
      continue;
    }
    --it->second.first;
    ++*requeue.done;
    if (it->second.second > 0) {
      --it->second.second;
      ++*requeue.failed;
    }
  }
  if (todo.empty()) return problem_response(409, "Nothing to resume", "every point of sweep " + id + " has its run");
  return launch(*rec, grid_work(std::move(points), std::move(todo)), requeue);
}

std::vector<db::RunRecord> SweepService::sweep_runs(const std::string& id) const {
  std::vector<db::RunRecord> runs;
  db::RunQuery q;
  q.sweep_id = id;
  q.sort = "id";
  q.limit = 500;
  for (;;) {
    db::RunPage page = store_.list_runs(q);
    for (auto& r : page.items) runs.push_back(std::move(r));
    if (!page.next_cursor) break;
    q.cursor = page.next_cursor;
  }
  return runs;
}

HttpResponse SweepService::create_paper(HttpRequest& req) {
  bool quick = false;
  // The body is optional (none means the full studies), its media type is not: an empty POST
  // without application/json is what a cross-site no-cors request sends, and it starts nothing.
  if (!is_json_body(req)) return unsupported_media_type(req);
  if (!req.body.empty()) {
    json body;
    if (auto refused = read_json_body(req, body)) return *refused;
    std::vector<api::FieldError> errors;
    if (!body.is_object()) {
      errors.push_back({"body", body, "a JSON object such as {\"quick\": true}"});
    } else {
      api::FieldReader r(&body, "", errors);
      if (const json* q = r.raw("quick")) {
        if (q->is_boolean()) quick = q->get<bool>();
        else r.fail("quick", *q, "true or false");
      }
      r.finish();
    }
    if (!errors.empty()) {
      api::Problem p = api::invalid_fields(std::move(errors));
      p.title = "Invalid paper study request";
      return problem_response(p);
    }
  }
  const sweep::paper::Grids grids = sweep::paper::builtin_grids();
  const std::size_t total = sweep::paper::build_plan(grids, quick).points.size();
  const json spec = {{"study", "paper"}, {"quick", quick}};
  return start(spec, total, [this, grids, quick](const std::string& id, Live& live) {
    sweep::paper::Options opt;
    opt.quick = quick;
    opt.jobs = jobs();
    opt.runner = runner();
    opt.cancel = &live.cancel;
    opt.on_row = [&](const sweep::Point& p, const sweep::Row& row) { store_row(id, p, row); };
    opt.on_progress = progress_hook(live);
    sweep::paper::Outcome outcome = sweep::paper::run(grids, opt);
    outcome.command = std::string("POST /api/v1/paper {\"quick\": ") + (quick ? "true" : "false") + "}";
    if (!outcome.summary.cancelled) store_.put_sweep_report(id, sweep::paper::report_json(outcome).dump()).get();
    return outcome.summary.cancelled;
  });
}

HttpResponse SweepService::get(HttpRequest& req) {
  const auto rec = store_.get_sweep(req.params["id"]);
  if (!rec) return no_sweep(req.params["id"]);
  return json_response(200, document(*rec));
}

HttpResponse SweepService::list(HttpRequest&) {
  json items = json::array();
  for (const auto& s : store_.list_sweeps(100)) items.push_back(document(s));
  return json_response(200, {{"items", items}});
}

HttpResponse SweepService::results(HttpRequest& req) {
  const std::string id = req.params["id"];
  std::string format = req.query_value("format").value_or("");
  if (!format.empty() && format != "json" && format != "csv") {
    api::Problem p = api::invalid_fields({{"format", format, "one of \"json\" \"csv\""}});
    p.title = "Invalid parameters";
    return problem_response(p);
  }
  if (format.empty()) format = req.header("accept").find("text/csv") != std::string::npos ? "csv" : "json";
  const auto rec = store_.get_sweep(id);
  if (!rec) return no_sweep(id);
  std::vector<sweep::Point> points;
  if (auto refused = load_grid(*rec, points)) return *refused;
  json doc = sweep_results_json(points, sweep_runs(id));
  doc["sweep_id"] = id;
  doc["status"] = db::to_string(rec->status);
  doc["total"] = rec->total;
  doc["done"] = rec->done;
  if (format == "csv") {
    HttpResponse r;
    r.content_type = "text/csv; charset=utf-8";
    r.body = sweep_results_csv(doc);
    r.set_header("Content-Disposition", "attachment; filename=\"sweep-" + id + ".csv\"");
    return r;
  }
  return json_response(200, doc);
}

HttpResponse SweepService::report(HttpRequest& req) {
  const std::string id = req.params["id"];
  const auto rec = store_.get_sweep(id);
  if (!rec) return no_sweep(id);
  if (!is_paper(json::parse(rec->spec_json)))
    return problem_response(404, "No report",
                            "sweep " + id + " is not a paper study (POST /api/v1/paper); it has no report");
  if (rec->status == db::SweepState::running || rec->status == db::SweepState::queued)
    return problem_response(409, "Sweep still running",
                            "sweep " + id + " has " + std::to_string(rec->done) + " of " + std::to_string(rec->total) +
                                " runs done; its report is written when it completes");
  auto text = store_.get_sweep_report(id);
  if (!text)
    return problem_response(
        404, "No report",
        "sweep " + id + " is " + db::to_string(rec->status) + ": a report is written only when every run has finished");
  HttpResponse r;
  r.status = 200;
  r.body = std::move(*text);
  return r;
}

HttpResponse SweepService::cancel(HttpRequest& req) {
  const std::string id = req.params["id"];
  const auto rec = store_.get_sweep(id);
  if (!rec) return no_sweep(id);
  if (!scheduler_.cancel(id))
    return problem_response(409, "Sweep not running", "sweep " + id + " is " + db::to_string(rec->status));
  return json_response(200, document(*rec));
}

}  // namespace eelab::server
