#pragma once
// /api/v1/sweeps: a sweep (base request + axes, the sweep engine's JSON — sweep/grid.hpp) runs
// in the background through the sweep engine; every finished point is stored as a run carrying
// the sweep's id, and the sweep's counts are kept in the run store.
//   POST   /api/v1/sweeps        201 with the sweep document (422 when any point is invalid)
//   GET    /api/v1/sweeps        the newest sweeps
//   GET    /api/v1/sweeps/{id}   progress: total, done, failed, runs/s, ETA
//   DELETE /api/v1/sweeps/{id}   cancel a running sweep (finished points stay stored)

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "db/run_store.hpp"
#include "server/router.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

class SweepService {
 public:
  SweepService(db::RunStore& store, const ServerConfig& config);
  ~SweepService();  // cancels running sweeps and waits for them
  void add_routes(Router& router);
  void shutdown();

  HttpResponse create(HttpRequest& req);
  HttpResponse get(HttpRequest& req);
  HttpResponse list(HttpRequest& req);
  HttpResponse cancel(HttpRequest& req);

 private:
  struct Live {
    std::atomic<bool> cancel{false};
    std::atomic<double> runs_per_s{0}, eta_s{-1};
    std::atomic<bool> finished{false};
    std::thread thread;
  };
  nlohmann::json document(const db::SweepRecord& rec) const;

  db::RunStore& store_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Live>> live_;
  bool stopping_ = false;
};

}  // namespace eelab::server
