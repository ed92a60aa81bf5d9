// `eelab worker`: runs the runs of a shared PostgreSQL store's queue (db/job_queue.hpp) on this
// machine's cores, for a front end (`eelab serve --workers 0`) or a batch job (Slurm). It talks
// to the database only.
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "api/run_request_json.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/usage.hpp"
#include "db/open_store.hpp"
#include "server/run_recorder.hpp"
#include "sim/simulate.hpp"

namespace eelab::cli {

namespace {

const char* kWorkerHelp = R"(eelab worker --db postgresql://… [options]

Claims queued runs from a shared PostgreSQL store (the runs of `eelab serve --workers 0`), runs
them here and stores each result in the same transaction that ends the claim. A run whose worker
died (kill -9 included) is re-queued once by the next worker that looks (docs/database.md).

Options:
  --db URL                 the shared store (also EELAB_DB); required, PostgreSQL only
  --jobs N                 runs at once (hardware concurrency), 1..256
  --max-jobs N             stop after N runs (0: no limit)
  --exit-when-idle S       exit once the queue has been empty for S seconds (batch jobs);
                           without it the worker waits for work until SIGTERM/SIGINT
  --poll-ms N              how often an idle worker looks at the queue (200), 10..60000
Exit codes: 0 ok, 1 the store cannot be used, 2 invalid options (a problem document on stderr).
SIGTERM/SIGINT: no new claims; the runs in progress finish and are stored, then it exits.
)";

struct WorkerOptions {
  std::string db;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  long max_jobs = 0;
  long exit_when_idle_s = -1;
  long poll_ms = 200;
};

// Throws api::ProblemError (the usage problem, exit 2) for a bad argument (cli/options.hpp).
WorkerOptions parse(const std::vector<std::string>& args) {
  WorkerOptions o;
  if (const char* e = std::getenv("EELAB_DB")) o.db = e;
  OptionReader r(args, "worker");
  while (r.next()) {
    if (r.is({"--db"})) o.db = r.value();
    else if (r.is({"--jobs"})) o.jobs = static_cast<int>(r.integer(1, 256));
    else if (r.is({"--max-jobs"})) o.max_jobs = r.integer(0, 1L << 40);
    else if (r.is({"--exit-when-idle"})) o.exit_when_idle_s = r.integer(0, 86400 * 7);
    else if (r.is({"--poll-ms"})) o.poll_ms = r.integer(10, 60000);
    else r.fail("unknown option \"" + r.arg() + "\"");
  }
  if (o.db.empty()) r.fail("--db postgresql://… is required (or EELAB_DB)");
  return o;
}

// One claimed run: simulated with a watcher that stops it when the run is cancelled on the
// front end; its end stored (a conflict means the claim was lost: the result is dropped).
void run_one(db::JobQueue& queue, const db::ClaimedRun& job) {
  db::FinishRun f;
  try {
    const RunSpec spec = api::parse_run_request_text(job.normalized_request_json);
    std::atomic<bool> cancel{false};
    // The watcher asks the store once a second whether the run was cancelled; it is woken the
    // moment the run ends (a sleep would hold every run's result back by up to its length).
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::thread watcher([&] {
      std::unique_lock lock(m);
      while (!cv.wait_for(lock, std::chrono::seconds(1), [&] { return done; })) {
        lock.unlock();
        try {
          if (queue.is_cancelled(job.id)) cancel = true;
        } catch (const std::exception&) {  // the store is away for a moment: look again later
        }
        lock.lock();
      }
    });
    const auto stop_watching = [&] {
      {
        std::lock_guard lock(m);
        done = true;
      }
      cv.notify_all();
      watcher.join();
    };
    RunHooks hooks;
    hooks.cancel = &cancel;
    RunResult result;
    try {
      result = simulate(spec, hooks);
    } catch (...) {
      stop_watching();
      throw;
    }
    stop_watching();
    if (cancel) {
      std::cerr << "eelab worker: run " << job.id << " was cancelled on the front end\n";
      return;
    }
    f = server::finished_run(spec, result);  // the row a server's run stores
  } catch (const std::exception& e) {        // a request this eelab cannot run (another version?)
    f = db::FinishRun{};
    f.status = db::RunState::failed;
    f.message = std::string("failed: the worker could not run it: ") + e.what();
  }
  try {
    queue.store().finish_run(job.id, std::move(f)).get();
    std::cerr << "eelab worker: run " << job.id << " (attempt " << job.attempt << ") stored\n";
  } catch (const db::ConflictError& e) {
    std::cerr << "eelab worker: run " << job.id << ": its result is not stored: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "eelab worker: run " << job.id << ": its end could not be stored: " << e.what() << "\n";
  }
}

}  // namespace

int worker_command(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << kWorkerHelp;
      return 0;
    }
  WorkerOptions o;
  try {
    o = parse(args);
  } catch (const api::ProblemError& e) {
    return print_problem(e.problem());
  }
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::unique_ptr<db::JobQueue> queue;
  try {
    queue = db::open_job_queue(o.db);
  } catch (const db::StoreError& e) {
    std::cerr << "eelab worker: cannot use the database \"" << db::redacted_url(o.db) << "\": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "eelab worker: " << queue->store().describe() << ", " << o.jobs << " job(s) at once\n";

  std::atomic<bool> stopping{false};
  std::atomic<long> started{0};
  std::atomic<int> busy{0};
  std::mutex idle_mutex;
  auto last_work = std::chrono::steady_clock::now();

  std::thread signals([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "eelab worker: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ", finishing the runs in progress\n";
    stopping = true;
    sigwait(&stop_signals, &sig);
    std::_Exit(130);  // a second signal: at once (the runs in progress are re-queued by the next worker)
  });
  signals.detach();

  std::vector<std::thread> threads;
  for (int t = 0; t < o.jobs; ++t)
    threads.emplace_back([&, t] {
      auto next_orphan_check = std::chrono::steady_clock::now();
      while (!stopping) {
        if (o.max_jobs > 0 && started.load() >= o.max_jobs) return;
        std::optional<db::ClaimedRun> job;
        try {
          if (t == 0 && std::chrono::steady_clock::now() >= next_orphan_check) {
            if (const auto n = queue->requeue_orphans(); n > 0)
              std::cerr << "eelab worker: " << n
                        << " run(s) of ended workers re-queued (or failed on their second attempt)\n";
            next_orphan_check = std::chrono::steady_clock::now() + std::chrono::seconds(2);
          }
          if (o.max_jobs == 0 || started.fetch_add(1) < o.max_jobs) {
            job = queue->claim_run();
            if (!job && o.max_jobs > 0) started.fetch_sub(1);
          } else {
            return;
          }
        } catch (const std::exception& e) {
          std::cerr << "eelab worker: the queue cannot be read now: " << e.what() << "\n";
        }
        if (job) {
          ++busy;
          run_one(*queue, *job);
          --busy;
          std::lock_guard lock(idle_mutex);
          last_work = std::chrono::steady_clock::now();
          continue;
        }
        {
          std::lock_guard lock(idle_mutex);
          if (o.exit_when_idle_s >= 0 && busy == 0 &&
              std::chrono::steady_clock::now() - last_work >= std::chrono::seconds(o.exit_when_idle_s)) {
            stopping = true;
            return;
          }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(o.poll_ms));
      }
    });
  for (auto& th : threads) th.join();
  std::cerr << "eelab worker: done\n";
  return 0;
}

}  // namespace eelab::cli
