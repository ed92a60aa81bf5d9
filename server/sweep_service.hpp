#pragma once
// /api/v1/sweeps: a sweep (base request + axes, the sweep engine's JSON — sweep/grid.hpp) runs
// in the background through the sweep engine; every finished point is stored as a run carrying
// the sweep's id, and the sweep's counts are kept in the run store.
//   POST   /api/v1/sweeps               201 with the sweep document (422 when any point is invalid)
//   POST   /api/v1/paper                201: the paper's studies (sweep/paper.hpp) as a sweep
//   GET    /api/v1/sweeps               the newest sweeps
//   GET    /api/v1/sweeps/{id}          progress: total, done, failed, runs/s, ETA
//   GET    /api/v1/sweeps/{id}/results  the stored runs on the sweep's grid (sweep_results.hpp)
//   GET    /api/v1/sweeps/{id}/report   a completed paper study's report (paper::report_json)
//   POST   /api/v1/sweeps/{id}/resume   run again the points of a stopped sweep that have no run
//   DELETE /api/v1/sweeps/{id}          cancel a queued or running sweep (finished points stay stored)
//
// Sweeps run one at a time (--max-sweeps), each on --workers threads, in the order they were
// created; the others wait with status queued. More than --max-pending-sweeps queued or
// running sweeps get 503. The scheduling (queue, turns, threads, cancellation) is
// server/sweep_scheduler, which knows no HTTP; this file holds the handlers, each sweep's Work
// (running its points and storing each finished one) and the documents.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "db/store.hpp"
#include "server/cpu_budget.hpp"
#include "server/router.hpp"
#include "server/server_config.hpp"
#include "server/sweep_scheduler.hpp"
#include "sweep/engine.hpp"

namespace eelab::server {

class SweepService {
 public:
  // `cpu`: the server's --workers budget; every sweep point holds a slot while it runs.
  SweepService(db::Store& store, const ServerConfig& config, CpuBudget* cpu = nullptr);
  ~SweepService();  // cancels running sweeps and waits for them
  void add_routes(Router& router);
  void shutdown();

  HttpResponse create(HttpRequest& req);
  HttpResponse create_paper(HttpRequest& req);
  HttpResponse get(HttpRequest& req);
  HttpResponse list(HttpRequest& req);
  HttpResponse results(HttpRequest& req);
  HttpResponse report(HttpRequest& req);
  HttpResponse cancel(HttpRequest& req);
  HttpResponse resume(HttpRequest& req);

 private:
  using Live = SweepScheduler::Live;
  using Work = SweepScheduler::Work;  // runs the points, calling store_row for each finished one

  using ProgressHook = std::function<void(const sweep::Progress&)>;

  nlohmann::json document(const db::SweepRecord& rec) const;
  // 503 while the server stops or when --max-pending-sweeps are queued or running.
  std::optional<HttpResponse> admit();
  // Records a new sweep (queued) and launches it: 201.
  HttpResponse start(const nlohmann::json& spec, std::size_t total, Work work);
  // Hands the recorded sweep to the scheduler: 201 with the sweep's document, or 200 for a
  // resumed one, whose `requeue` update (status queued, counts) is applied first.
  HttpResponse launch(const db::SweepRecord& rec, Work work, std::optional<db::SweepUpdate> requeue);
  // The problem document of a refusal (503, or 409 for a sweep already queued).
  HttpResponse refusal_response(const SweepScheduler::Refusal& r, const std::string& id) const;
  // Runs the grid's points at the indices `todo`, storing each finished one.
  Work grid_work(std::vector<sweep::Point> points, std::vector<std::size_t> todo);
  std::optional<HttpResponse> load_grid(const db::SweepRecord& rec,
                                        std::vector<sweep::Point>& points) const;  // 409 if unreadable
  std::vector<db::RunRecord> sweep_runs(const std::string& id) const;              // every run of the sweep
  void store_row(const std::string& sweep_id, const sweep::Point& point, const sweep::Row& row);
  ProgressHook progress_hook(Live& live);  // runs/s and ETA into `live`
  unsigned jobs() const;                   // threads of one sweep (--workers)
  sweep::Runner runner() const;            // simulate, holding a CPU slot
  CpuBudget* cpu_;

  db::Store& store_;
  const ServerConfig& config_;
  std::mutex resume_mutex_;   // resumes one at a time
  SweepScheduler scheduler_;  // last: its threads (running this service's Work) end first
};

}  // namespace eelab::server
