#pragma once
// The /api/v1/runs endpoints: create (POST), read, list, export, patch, cancel/purge, samples.
// Handlers take and return plain HttpRequest/HttpResponse values; runs are executed by the
// RunManager and stored by the db::Store. A run is answered `completed` only once its
// result is committed.

#include <mutex>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "db/store.hpp"
#include "server/list_page_cache.hpp"
#include "server/metrics.hpp"
#include "server/router.hpp"
#include "server/run_manager.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

class RunService {
 public:
  RunService(db::Store& store, const ServerConfig& config);

  // The callbacks the RunManager calls on its workers.
  RunCallbacks callbacks();
  void attach(RunManager& manager) { manager_ = &manager; }
  void add_routes(Router& router);

  HttpResponse create(HttpRequest& req);
  HttpResponse get(HttpRequest& req);
  HttpResponse list(HttpRequest& req);
  HttpResponse export_runs(HttpRequest& req);
  HttpResponse patch(HttpRequest& req);
  HttpResponse remove(HttpRequest& req);
  HttpResponse samples(HttpRequest& req);
  HttpResponse control(HttpRequest& req);  // POST {id}/control {"action": "pause"|"resume"|"stop"}
  HttpResponse inputs(HttpRequest& req);   // PATCH {id}/inputs {"gait": {...}} | {"thrust": {"tau": [...]}}

  // Counters and histograms of /metrics that runs update (server/metrics.hpp).
  ServerMetrics& metrics() { return metrics_; }

  // The run document of a record (with live progress while running).
  nlohmann::json run_document(const db::RunRecord& record) const;

 private:
  void forget(const std::string& id);  // drops a cached document

  db::Store& store_;
  const ServerConfig& config_;
  RunManager* manager_ = nullptr;
  ServerMetrics metrics_;
  static constexpr std::size_t kDocCacheEntries = 10'000;
  const bool cache_documents_;  // false on a shared store (see the constructor)
  std::mutex cache_mutex_;
  std::unordered_map<std::string, std::string> doc_cache_;  // finished runs' documents
  ListPageCache pages_;                                     // written list pages (--list-cache-mb)
};

// Maps the store's exceptions (and api::ProblemError) to problem responses; rethrows others.
HttpResponse problem_for_current_exception();

}  // namespace eelab::server
