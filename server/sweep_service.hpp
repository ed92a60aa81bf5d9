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
// running sweeps get 503.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "db/store.hpp"
#include "server/cpu_budget.hpp"
#include "server/router.hpp"
#include "server/server_config.hpp"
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
  struct Live {
    std::atomic<bool> cancel{false};
    std::atomic<double> runs_per_s{0}, eta_s{-1};
    std::atomic<bool> finished{false};
    std::thread thread;
  };
  // What a sweep's thread does: runs the points, calling store_row for each finished one;
  // returns whether it was cancelled (an exception marks the sweep failed).
  using Work = std::function<bool(const std::string& id, Live& live)>;

  using ProgressHook = std::function<void(const sweep::Progress&)>;

  nlohmann::json document(const db::SweepRecord& rec) const;
  // 503 while the server stops or when --max-pending-sweeps are queued or running.
  std::optional<HttpResponse> admit();
  // Records a new sweep (queued) and launches it: 201.
  HttpResponse start(const nlohmann::json& spec, std::size_t total, Work work);
  // Queues the recorded sweep and starts its thread (run_queued): 201 with the sweep's document,
  // or 200 for a resumed one, whose `requeue` update (status queued, counts) is applied first.
  HttpResponse launch(const db::SweepRecord& rec, Work work, std::optional<db::SweepUpdate> requeue);
  // The sweep's thread: waits for its turn, runs `work`, stores the final status.
  void run_queued(const std::string& id, Live& live, const Work& work);
  // Runs the grid's points at the indices `todo`, storing each finished one.
  Work grid_work(std::vector<sweep::Point> points, std::vector<std::size_t> todo);
  std::optional<HttpResponse> load_grid(const db::SweepRecord& rec, std::vector<sweep::Point>& points) const;  // 409 if unreadable
  std::vector<db::RunRecord> sweep_runs(const std::string& id) const;  // every run of the sweep
  void store_row(const std::string& sweep_id, const sweep::Point& point, const sweep::Row& row);
  ProgressHook progress_hook(Live& live);  // runs/s and ETA into `live`
  unsigned jobs() const;                   // threads of one sweep (--workers)
  sweep::Runner runner() const;            // simulate, holding a CPU slot
  CpuBudget* cpu_;
  std::size_t pending() const;             // queued or running sweeps; call with mutex_ held
  std::optional<HttpResponse> too_many() const;  // 503 at --max-pending-sweeps; call with mutex_ held

  db::Store& store_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::mutex resume_mutex_;  // resumes one at a time
  std::map<std::string, std::shared_ptr<Live>> live_;
  std::deque<std::string> waiting_;  // queued sweeps, oldest first
  int running_ = 0;
  std::condition_variable turn_;     // a slot freed, a sweep was cancelled or the server stops
  bool stopping_ = false;
};

}  // namespace eelab::server
