#pragma once
// /api/v1/optimizations (issue 16): an optimization problem (optimize/problem.hpp, the document
// `eelab optimize` reads) runs in the background; its simulations hold slots of the server's CPU
// budget (--workers, server/cpu_budget.hpp), never an io thread, and every evaluation is stored
// as a run tagged "optimization:<id>" (GET /api/v1/runs?tag=optimization:<id> lists them).
//   POST   /api/v1/optimizations        201 {id, status, progress, links}; 422 for a bad problem
//   GET    /api/v1/optimizations/{id}   status (running, completed, cancelled, failed), progress
//                                       {evaluations, max_evaluations, best, elapsed_s, eta_s}, and
//                                       once finished `result`, the document `eelab optimize` prints
//   DELETE /api/v1/optimizations/{id}   cancel (the evaluations so far stay stored)
//   GET    /api/v1/optimizations/{id}/stream   WebSocket: a "progress" frame on connecting and at
//                                       every evaluation, {"type":"progress", "id", "status",
//                                       "progress": {as above}}, then one {"type":"summary", "id",
//                                       "status", "progress", "links"} when it ends (GET the
//                                       resource for the result) and a normal close (1000), as
//                                       a run's stream ends. Progress frames may be dropped
//                                       for a client that reads slowly (then a "lag" frame), the
//                                       summary never. Messages from the client get an error reply.
// At most kMaxRunningOptimizations run at once (503 otherwise). The optimizations themselves
// are kept in memory, the newest kMaxKeptOptimizations: a restarted server forgets them (their
// runs stay in the store).

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "db/store.hpp"
#include "optimize/evaluation.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/problem.hpp"
#include "server/cpu_budget.hpp"
#include "server/http_session.hpp"
#include "server/router.hpp"
#include "server/server_config.hpp"
#include "server/ws_session.hpp"

namespace eelab::server {

inline constexpr std::size_t kMaxRunningOptimizations = 2;
inline constexpr std::size_t kMaxKeptOptimizations = 100;

class OptimizationService {
 public:
  OptimizationService(db::Store& store, const ServerConfig& config, CpuBudget* cpu);
  ~OptimizationService();  // cancels the running optimizations and waits for them
  void add_routes(Router& router);
  void shutdown();

  HttpResponse create(HttpRequest& req);
  HttpResponse get(HttpRequest& req);
  HttpResponse cancel(HttpRequest& req);
  // Decides a WebSocket upgrade to /api/v1/optimizations/{id}/stream (call it off the io thread).
  UpgradeDecision decide_upgrade(HttpRequest& parsed, WsLimits limits = {});
  static bool is_stream_path(const std::string& path);

 private:
  struct Job {
    std::string id, created_at;
    optimize::Problem problem;
    std::atomic<bool> cancel{false};
    std::atomic<bool> finished{false};
    mutable std::mutex mutex;  // guards the fields below
    std::string status = "running", message;
    optimize::Progress progress;
    nlohmann::json result;                               // null until finished
    std::vector<std::weak_ptr<Subscriber>> subscribers;  // stream clients
    std::thread thread;
  };
  nlohmann::json document(const Job& job) const;
  nlohmann::json progress_json(const Job& job) const;  // job.mutex held
  // Sends a progress (or, once finished, the summary) frame to every stream client; job.mutex held.
  void publish(Job& job);
  void run(Job& job);
  // The one place this service writes to the run store: an evaluation as a finished run.
  void store_evaluation(const std::string& id, const optimize::Evaluation& e);

  CpuBudget* cpu_;
  db::Store& store_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  bool stopping_ = false;
  std::map<std::string, std::shared_ptr<Job>> jobs_;  // by id (ids sort by creation)
};

}  // namespace eelab::server
