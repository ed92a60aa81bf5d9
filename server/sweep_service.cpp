#include "server/sweep_service.hpp"

#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "api/version.hpp"
#include "sweep/engine.hpp"
#include "sweep/grid.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {
constexpr std::size_t kMaxServerSweepPoints = 20'000;  // one sweep's runs, each stored

db::RunState state_of(const std::string& status) {
  if (status == "completed") return db::RunState::completed;
  if (status == "time_limit") return db::RunState::time_limit;
  if (status == "diverged") return db::RunState::diverged;
  if (status == "cancelled") return db::RunState::cancelled;
  return db::RunState::failed;  // invalid, error
}
}  // namespace

SweepService::SweepService(db::RunStore& store, const ServerConfig& config) : store_(store), config_(config) {}

SweepService::~SweepService() { shutdown(); }

void SweepService::shutdown() {
  std::map<std::string, std::shared_ptr<Live>> live;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    live = live_;
  }
  for (auto& [id, l] : live) l->cancel = true;
  for (auto& [id, l] : live)
    if (l->thread.joinable()) l->thread.join();
}

void SweepService::add_routes(Router& r) {
  r.add("POST", "/api/v1/sweeps", [this](HttpRequest& q) { return create(q); });
  r.add("GET", "/api/v1/sweeps", [this](HttpRequest& q) { return list(q); });
  r.add("GET", "/api/v1/sweeps/{id}", [this](HttpRequest& q) { return get(q); });
  r.add("DELETE", "/api/v1/sweeps/{id}", [this](HttpRequest& q) { return cancel(q); });
}

json SweepService::document(const db::SweepRecord& rec) const {
  json doc = {{"id", rec.id},
              {"status", db::to_string(rec.status)},
              {"created_at", rec.created_at},
              {"updated_at", rec.updated_at},
              {"total", rec.total},
              {"done", rec.done},
              {"failed", rec.failed},
              {"progress", rec.total > 0 ? double(rec.done) / double(rec.total) : 1.0},
              {"spec", json::parse(rec.spec_json)},
              {"runs", "/api/v1/runs?sweep_id=" + rec.id}};
  std::lock_guard lock(mutex_);
  if (auto it = live_.find(rec.id); it != live_.end() && !it->second->finished) {
    doc["runs_per_s"] = it->second->runs_per_s.load();
    const double eta = it->second->eta_s.load();
    doc["eta_s"] = eta >= 0 ? json(eta) : json(nullptr);
  } else {
    doc["runs_per_s"] = nullptr;
    doc["eta_s"] = nullptr;
  }
  return doc;
}

HttpResponse SweepService::create(HttpRequest& req) {
  std::string ct = req.header("content-type");
  if (ct.rfind("application/json", 0) != 0)
    return problem_response(415, "Unsupported media type", "the body must be application/json",
                            "/problems/unsupported-media-type");
  const sweep::SweepSpec spec = sweep::parse_sweep_spec_text(req.body);  // ProblemError → 400/422
  std::vector<sweep::Point> points = sweep::expand(spec);
  if (points.size() > kMaxServerSweepPoints) {
    api::Problem p = api::invalid_fields({{"axes", static_cast<double>(points.size()),
                                           "at most " + std::to_string(kMaxServerSweepPoints) + " points per sweep"}});
    p.title = "Sweep too large";
    return problem_response(p);
  }
  sweep::require_valid(points);  // every point must be a valid run request (422 otherwise)
  db::NewSweep ns;
  ns.spec_json = sweep::sweep_spec_json(spec).dump();
  ns.total = static_cast<std::int64_t>(points.size());
  ns.status = db::SweepState::running;
  const db::SweepRecord rec = store_.create_sweep(std::move(ns));

  auto live = std::make_shared<Live>();
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return problem_response(503, "Stopping", "the server is stopping");
    // Join the threads of sweeps that have ended.
    for (auto it = live_.begin(); it != live_.end();) {
      if (it->second->finished) {
        it->second->thread.join();
        it = live_.erase(it);
      } else {
        ++it;
      }
    }
    live_[rec.id] = live;
  }
  const std::string id = rec.id;
  const unsigned jobs = static_cast<unsigned>(std::max(1, config_.workers));
  live->thread = std::thread([this, id, live, jobs, points = std::move(points)] {
    sweep::SweepOptions opt;
    opt.jobs = jobs;
    opt.cancel = &live->cancel;
    opt.on_row = [&](const sweep::Row& row) {
      const sweep::Point& p = points[row.index];
      db::NewRun nr;
      nr.request_json = api::normalized_request(*p.spec).dump();
      nr.normalized_request_json = nr.request_json;
      nr.request_hash = p.hash;
      nr.version = api::version_string();
      nr.sweep_id = id;
      const db::RunRecord run = store_.create_run(std::move(nr));
      db::FinishRun f;
      f.status = state_of(row.status);
      f.message = row.message;
      if (row.result) {
        f.result_json = api::result_json(*p.spec, *row.result).dump();
        if (!row.result->samples.empty())
          f.samples = db::SampleTable{api::sample_columns(), api::sample_values(row.result->samples)};
      }
      store_.finish_run(run.id, std::move(f));
      db::SweepUpdate u;
      u.done_add = 1;
      u.failed_add = sweep::row_failed(row.status) ? 1 : 0;
      store_.update_sweep(id, u);
    };
    opt.on_progress = [&](const sweep::Progress& pr) {
      live->runs_per_s = pr.runs_per_s;
      live->eta_s = pr.eta_s.value_or(-1.0);
    };
    db::SweepUpdate fin;
    try {
      const sweep::SweepSummary s = sweep::run_sweep(points, opt);
      fin.status = s.cancelled ? db::SweepState::cancelled : db::SweepState::completed;
    } catch (const std::exception&) {
      fin.status = db::SweepState::failed;
    }
    store_.update_sweep(id, fin).get();
    live->finished = true;
  });
  store_.flush();
  const auto now = store_.get_sweep(id);
  auto resp = json_response(201, document(now ? *now : rec));
  resp.set_header("Location", "/api/v1/sweeps/" + id);
  return resp;
}

HttpResponse SweepService::get(HttpRequest& req) {
  const auto rec = store_.get_sweep(req.params["id"]);
  if (!rec) return problem_response(404, "Not found", "no sweep with id \"" + req.params["id"] + "\"");
  return json_response(200, document(*rec));
}

HttpResponse SweepService::list(HttpRequest&) {
  json items = json::array();
  for (const auto& s : store_.list_sweeps(100)) items.push_back(document(s));
  return json_response(200, {{"items", items}});
}

HttpResponse SweepService::cancel(HttpRequest& req) {
  const std::string id = req.params["id"];
  const auto rec = store_.get_sweep(id);
  if (!rec) return problem_response(404, "Not found", "no sweep with id \"" + id + "\"");
  std::shared_ptr<Live> live;
  {
    std::lock_guard lock(mutex_);
    if (auto it = live_.find(id); it != live_.end() && !it->second->finished) live = it->second;
  }
  if (!live) return problem_response(409, "Sweep not running", "sweep " + id + " is " + db::to_string(rec->status));
  live->cancel = true;
  return json_response(200, document(*rec));
}

}  // namespace eelab::server
