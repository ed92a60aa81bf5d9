#include "server/optimization_service.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

#include "api/json_text.hpp"
#include "api/version.hpp"
#include "server/auth.hpp"
#include "server/run_recorder.hpp"
#include "optimize/optimization.hpp"
#include "sim/simulate.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// "opt_" + creation time (sorts by creation) + random hex.
std::string new_id() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  char buf[48];
  std::snprintf(buf, sizeof buf, "opt_%010lld%04x%06x", static_cast<long long>(std::time(nullptr)),
                counter.fetch_add(1) & 0xffffu, rd() & 0xffffffu);
  return buf;
}

HttpResponse no_optimization(const std::string& id) {
  return problem_response(404, "Not found", "no optimization with id \"" + id + "\"");
}

}  // namespace

OptimizationService::OptimizationService(db::Store& store, const ServerConfig& config, CpuBudget* cpu)
    : cpu_(cpu), store_(store), config_(config) {}

OptimizationService::~OptimizationService() { shutdown(); }

void OptimizationService::shutdown() {
  std::map<std::string, std::shared_ptr<Job>> jobs;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs = jobs_;
  }
  for (auto& [id, j] : jobs) j->cancel = true;
  for (auto& [id, j] : jobs)
    if (j->thread.joinable()) j->thread.join();
}

void OptimizationService::add_routes(Router& r) {
  r.add("POST", "/api/v1/optimizations", [this](HttpRequest& q) { return create(q); });
  r.add("GET", "/api/v1/optimizations/{id}", [this](HttpRequest& q) { return get(q); });
  r.add("DELETE", "/api/v1/optimizations/{id}", [this](HttpRequest& q) { return cancel(q); });
  r.add("GET", "/api/v1/optimizations/{id}/stream", [](HttpRequest& q) { return upgrade_required(q); });
}

json OptimizationService::progress_json(const Job& job) const {
  const optimize::Progress& p = job.progress;
  return {{"evaluations", p.evaluations}, {"max_evaluations", job.problem.max_evaluations},
          {"cache_hits", p.cache_hits},   {"best", json_or_null(p.best)},
          {"elapsed_s", p.elapsed_s},     {"eta_s", job.finished ? json(nullptr) : json_or_null(p.eta_s)}};
}

json OptimizationService::document(const Job& job) const {
  std::lock_guard lock(job.mutex);
  json doc = {
      {"id", job.id},
      {"status", job.status},
      {"created_at", job.created_at},
      {"problem", optimize::problem_json(job.problem)},
      {"progress", progress_json(job)},
      {"runs_tag", "optimization:" + job.id},
      {"links", {{"self", "/api/v1/optimizations/" + job.id}, {"runs", "/api/v1/runs?tag=optimization:" + job.id}}},
      {"result", job.result}};
  if (!job.message.empty()) doc["message"] = job.message;
  return doc;
}

void OptimizationService::store_evaluation(const std::string& id, const optimize::Evaluation& e) {
  if (e.request.is_null()) return;  // an invalid request is not a run
  db::NewRun nr;
  nr.request_json = e.request.dump();
  nr.normalized_request_json = nr.request_json;
  nr.request_hash = e.request_hash;
  nr.version = api::version_string();
  nr.tags = {"optimization:" + id};
  const db::RunRecord run = store_.create_run(std::move(nr));
  db::FinishRun f;
  f.status = stored_state(e.status);
  f.message = e.message;
  if (!e.result.is_null()) f.result_json = e.result.dump();
  store_.finish_run(run.id, std::move(f));
}

void OptimizationService::run(Job& job) {
  optimize::OptimizationOptions o;
  o.jobs = static_cast<unsigned>(std::max(1, config_.workers));
  o.cancel = &job.cancel;
  o.runner = [cpu = cpu_](const RunSpec& spec, const RunHooks& hooks) {
    CpuBudget::Slot slot(cpu);
    return simulate(spec, hooks);
  };
  o.on_progress = [this, &job](const optimize::Progress& p) {
    std::lock_guard lock(job.mutex);
    job.progress = p;
    publish(job);
  };
  o.on_evaluation = [this, &job](const optimize::Evaluation& e) { store_evaluation(job.id, e); };
  json result;
  std::string status, message;
  try {
    result = optimize::run_optimization(job.problem, o);
    status = job.cancel ? "cancelled" : "completed";
    if (job.cancel) message = "cancelled: the result holds the evaluations so far";
  } catch (const std::exception& e) {
    status = "failed";
    message = std::string("failed: ") + e.what();
  }
  {
    std::lock_guard lock(job.mutex);
    job.result = std::move(result);
    job.status = status;
    job.message = message;
    job.finished = true;  // under the lock: a stream client sees the summary exactly once
    publish(job);
  }
}

void OptimizationService::publish(Job& job) {
  json frame =
      job.finished
          ? json{{"type", "summary"},
                 {"id", job.id},
                 {"status", job.status},
                 {"progress", progress_json(job)},
                 {"links", {{"self", "/api/v1/optimizations/" + job.id}}}}
          : json{{"type", "progress"}, {"id", job.id}, {"status", job.status}, {"progress", progress_json(job)}};
  const auto bytes = std::make_shared<const std::string>(api::dump_json_text(frame));
  const FrameKind kind = job.finished ? FrameKind::summary : FrameKind::state;
  std::erase_if(job.subscribers, [&](const std::weak_ptr<Subscriber>& w) {
    auto s = w.lock();
    if (!s) return true;
    s->deliver(bytes, false, kind);  // never blocks (a bounded queue; progress frames may drop)
    return false;
  });
}

bool OptimizationService::is_stream_path(const std::string& path) {
  const std::string prefix = "/api/v1/optimizations/", suffix = "/stream";
  return path.size() > prefix.size() + suffix.size() && path.rfind(prefix, 0) == 0 &&
         path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0 &&
         path.find('/', prefix.size()) == path.size() - suffix.size();
}

UpgradeDecision OptimizationService::decide_upgrade(HttpRequest& parsed, WsLimits limits) {
  auto refuse = [](HttpResponse r) { return UpgradeDecision{std::move(r), {}}; };
  if (!is_stream_path(parsed.path))
    return refuse(problem_response(404, "Not found", "no WebSocket endpoint at " + parsed.path));
  const std::string prefix = "/api/v1/optimizations/", suffix = "/stream";
  const std::string id = parsed.path.substr(prefix.size(), parsed.path.size() - prefix.size() - suffix.size());
  parsed.method = "GET";
  if (auto denied = check_auth(config_, parsed)) return refuse(*denied);
  if (!parsed.query.empty())
    return refuse(problem_response(api::invalid_fields(
        {{parsed.query.begin()->first, parsed.query.begin()->second, "unknown parameter (this stream takes none)"}})));
  std::shared_ptr<Job> job;
  {
    std::lock_guard lock(mutex_);
    if (auto it = jobs_.find(id); it != jobs_.end()) job = it->second;
  }
  if (!job) return refuse(no_optimization(id));
  UpgradeDecision d;
  d.accept = [this, job, limits](ServerStream&& stream, UpgradeRequest&& req, std::shared_ptr<ConnectionSlot> slot) {
    auto ws = std::make_shared<WsSession>(std::move(stream), limits, std::move(slot));
    ws->run(
        std::move(req),
        [this, job](std::shared_ptr<WsSession> self) {
          std::lock_guard lock(job->mutex);
          job->subscribers.push_back(self);
          publish(*job);  // this client's first frame (the others get one more progress frame)
        },
        [](std::shared_ptr<WsSession> self, const std::string&) {
          self->send_text(api::dump_json_text(
              json{{"type", "error"}, {"detail", "this stream is read-only: cancel with DELETE on the optimization"}}));
        },
        [](WsSession*) {});
  };
  return d;
}

HttpResponse OptimizationService::create(HttpRequest& req) {
  if (!is_json_body(req)) return unsupported_media_type(req);
  optimize::Problem problem = optimize::parse_problem_text(req.body);  // ProblemError -> 400/422
  auto job = std::make_shared<Job>();
  job->id = new_id();
  job->created_at = utc_now();
  job->problem = std::move(problem);
  job->progress.budget = job->problem.max_evaluations;
  std::vector<std::shared_ptr<Job>> ended;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return problem_response(503, "Stopping", "the server is stopping");
    std::size_t running = 0;
    for (const auto& [id, j] : jobs_) running += !j->finished;
    if (running >= kMaxRunningOptimizations) {
      auto r = problem_response(503, "Too many optimizations",
                                std::to_string(running) + " optimizations are running (at most " +
                                    std::to_string(kMaxRunningOptimizations) + ")");
      r.set_header("Retry-After", "10");
      return r;
    }
    // Forget the oldest finished ones beyond the number kept.
    while (jobs_.size() >= kMaxKeptOptimizations) {
      auto it = jobs_.begin();
      while (it != jobs_.end() && !it->second->finished) ++it;
      if (it == jobs_.end()) break;
      ended.push_back(it->second);
      jobs_.erase(it);
    }
    jobs_[job->id] = job;
    job->thread = std::thread([this, j = job.get()] { run(*j); });
  }
  for (auto& j : ended)
    if (j->thread.joinable()) j->thread.join();  // finished: returns at once
  HttpResponse resp = json_response(201, document(*job));
  resp.set_header("Location", "/api/v1/optimizations/" + job->id);
  return resp;
}

HttpResponse OptimizationService::get(HttpRequest& req) {
  const std::string id = req.params["id"];
  std::shared_ptr<Job> job;
  {
    std::lock_guard lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return no_optimization(id);
    job = it->second;
  }
  return json_response(200, document(*job));
}

HttpResponse OptimizationService::cancel(HttpRequest& req) {
  const std::string id = req.params["id"];
  std::shared_ptr<Job> job;
  {
    std::lock_guard lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return no_optimization(id);
    job = it->second;
  }
  if (job->finished)
    return problem_response(
        409, "Conflict",
        "optimization \"" + id + "\" is not running (" + document(*job)["status"].get<std::string>() + ")");
  job->cancel = true;
  return json_response(200, document(*job));
}

}  // namespace eelab::server
