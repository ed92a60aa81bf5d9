// `eelab serve`: the REST server on an embedded SQLite run store.
#include <malloc.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "api/json_text.hpp"
#include "api/problem.hpp"
#include "cli/commands.hpp"
#include "db/open_store.hpp"
#include "server/auth.hpp"
#include "server/blocking_pool.hpp"
#include "server/metrics.hpp"
#include "server/cpu_budget.hpp"
#include "server/optimization_service.hpp"
#include "server/http_server.hpp"
#include "server/meta_handlers.hpp"
#include "server/origin_check.hpp"
#include "server/router.hpp"
#include "server/run_manager.hpp"
#include "server/run_service.hpp"
#include "server/server_config.hpp"
#include "server/static_files.hpp"
#include "server/stream_service.hpp"
#include "server/sweep_service.hpp"
#include "server/tls_context.hpp"

namespace eelab::cli {

namespace {

int usage_error(const std::string& detail) {
  api::Problem p;
  p.type = "/problems/usage";
  p.title = "Invalid server configuration";
  p.status = 400;
  p.detail = detail;
  std::cerr << api::dump_json_text(p.to_json(), 2) << "\n";
  return 2;
}

std::string default_web_root() {
  namespace fs = std::filesystem;
  for (const fs::path& p : {fs::path("web"), fs::path(EELAB_SOURCE_DIR) / "web"})
    if (fs::exists(p / "index.html")) return p.string();
  return "";
}

}  // namespace

int serve_command(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << server::kServeHelp;
      return 0;
    }
  server::ServerConfig config;
  std::shared_ptr<boost::asio::ssl::context> tls;  // null: plain HTTP
  try {
    config = server::parse_server_config(args);
    server::finalize_server_config(config);
    if (config.tls()) tls = server::make_tls_context(config.tls_cert_file, config.tls_key_file);
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  }
  if (config.web_root.empty()) config.web_root = default_web_root();

  // glibc gives a thread arena's free top back to the kernel once it is over M_TRIM_THRESHOLD
  // (128 KiB at first). A list page's buffers (~35 KiB for 50 runs) then come back as new pages,
  // faulted in again at the next request: a quarter of the server's CPU on an uncached list page
  // (docs/benchmarks.md, issue 14 goal 5). 16 MiB of free memory per arena is kept instead,
  // unless MALLOC_TRIM_THRESHOLD_ says otherwise.
  if (!std::getenv("MALLOC_TRIM_THRESHOLD_")) mallopt(M_TRIM_THRESHOLD, 16 << 20);

  // Block the stop signals in every thread; the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  std::unique_ptr<db::Store> store;
  try {
    store = db::open_store(config.db_path);
  } catch (const db::OpenError& e) {
    std::cerr << "eelab serve: cannot use the database \"" << db::redacted_url(config.db_path) << "\": " << e.what()
              << "\n";
    return 1;
  }
  const auto cancelled = store->mark_unfinished_as_cancelled();
  if (cancelled.runs > 0)
    std::cerr << "eelab serve: " << cancelled.runs << " run(s) left unfinished by the last shutdown marked cancelled\n";

  server::raise_open_file_limit();
  server::CpuBudget cpu(config.workers);
  server::RunService runs(*store, config);
  server::SessionLimits limits;
  limits.cpu = &cpu;
  limits.max_paced_lifetime = std::chrono::seconds(config.max_paced_lifetime_s);
  limits.max_paused = std::chrono::seconds(config.max_paused_s);
  server::RunManager manager(config.workers, config.max_queued, runs.callbacks(), limits, config.max_sessions);
  runs.attach(manager);
  server::WsLimits ws_limits;
  ws_limits.stall_timeout = std::chrono::seconds(config.stall_timeout_s);
  ws_limits.ping_interval = std::chrono::seconds(std::max(1, config.stall_timeout_s / 3));
  server::RunWatch watch(*store, std::chrono::milliseconds(config.event_poll_ms));
  server::StreamService streams(*store, manager, config, ws_limits, &watch);
  server::SweepService sweeps(*store, config, &cpu);
  server::OptimizationService optimizations(*store, config, &cpu);

  server::Router router;
  server::add_meta_routes(router, [&] {
    return server::HealthInfo{manager.queued(), manager.running(), config.workers};
  });
  runs.add_routes(router);
  sweeps.add_routes(router);
  router.add("GET", "/metrics", [&](server::HttpRequest&) {
    server::MetricsGauges g;
    g.queued = manager.queued();
    g.running = manager.running();
    g.paced = manager.paced_running();
    g.stream_clients = streams.clients();
    g.workers = config.workers;
    g.store_events = watch.events();
    g.watched_runs = watch.watched();
    for (const auto& s : store->list_sweeps())
      if (s.status == db::SweepState::queued || s.status == db::SweepState::running)
        g.sweeps.push_back({s.id, s.done, s.failed, s.total});
    server::HttpResponse r;
    r.content_type = "text/plain; version=0.0.4; charset=utf-8";
    r.body = server::metrics_text(runs.metrics(), g);
    return r;
  });
  optimizations.add_routes(router);
  server::StaticFiles statics(config.web_root);
  router.fallback([&](server::HttpRequest& req) {
    if (req.path.rfind("/api/", 0) == 0)
      return server::problem_response(404, "Not found", "no resource at " + req.path);
    return statics.serve(req);
  });

  // Every request: Host and Origin first, then the token; quick routes are answered on the io
  // thread, the rest on the blocking pool (nothing waits on an io thread).
  auto answer = [&](server::HttpRequest& req) {
    if (auto denied = server::check_auth(config, req)) return *denied;
    try {
      return router.dispatch(req);
    } catch (...) {
      return server::problem_for_current_exception();
    }
  };
  server::BlockingPool blocking(config.blocking_threads);
  server::HttpServer http(
      config,
      [&](server::HttpRequest&& req, server::Respond answered) {
        server::Respond respond = [&runs, answered = std::move(answered)](server::HttpResponse r) {
          runs.metrics().count_response(r.status);
          answered(std::move(r));
        };
        if (auto refused = server::check_host(config, req)) return respond(std::move(*refused));
        if (auto refused = server::check_origin(config, req, false)) return respond(std::move(*refused));
        if (router.runs_on_io_thread(req)) return respond(answer(req));
        blocking.post(
            [&answer, req = std::move(req), respond = std::move(respond)]() mutable { respond(answer(req)); });
      },
      [&](server::HttpRequest&& req, server::Decide decide) {
        if (auto refused = server::check_host(config, req)) return decide({std::move(*refused), {}});
        if (auto refused = server::check_origin(config, req, true)) return decide({std::move(*refused), {}});
        blocking.post(
            [&streams, &optimizations, &ws_limits, req = std::move(req), decide = std::move(decide)]() mutable {
              server::UpgradeDecision d;
              try {
                d = server::OptimizationService::is_stream_path(req.path) ? optimizations.decide_upgrade(req, ws_limits)
                                                                          : streams.decide(req);
              } catch (...) {
                d = {server::problem_for_current_exception(), {}};
              }
              decide(std::move(d));
            });
      },
      [&blocking](std::function<void()> work) { blocking.post(std::move(work)); }, tls);
  unsigned short port = 0;
  try {
    port = http.listen();
  } catch (const std::exception& e) {
    std::cerr << "eelab serve: cannot listen on " << config.host << ":" << config.port << ": " << e.what() << "\n";
    return 1;
  }
  http.start();
  std::cout << "eelab serve: listening on " << (tls ? "https" : "http") << "://" << config.host << ":" << port
            << " (db " << db::redacted_url(config.db_path) << ", " << config.workers << " workers)" << std::endl;

  int sig = 0;
  sigwait(&stop_signals, &sig);
  std::cerr << "eelab serve: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ", stopping\n";
  // A second SIGINT/SIGTERM while draining exits at once (the store's committed runs are safe:
  // SQLite's journal makes every acknowledged write durable).
  std::thread second_signal([&stop_signals] {
    int again = 0;
    sigwait(&stop_signals, &again);
    std::cerr << "eelab serve: second " << (again == SIGTERM ? "SIGTERM" : "SIGINT") << ", exiting now\n";
    std::_Exit(130);
  });
  second_signal.detach();
  http.stop();
  blocking.join();  // handlers in flight finish (their answers go nowhere: the io threads have stopped)
  http.join();
  manager.shutdown(config.finish_on_stop);
  sweeps.shutdown();
  optimizations.shutdown();
  store->flush();
  store.reset();
  std::cerr << "eelab serve: stopped\n";
  return 0;
}

}  // namespace eelab::cli
