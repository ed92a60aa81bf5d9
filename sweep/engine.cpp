#include "sweep/engine.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "sim/robot_registry.hpp"

namespace eelab::sweep {

bool row_failed(const std::string& status) { return status == "diverged" || status == "invalid" || status == "error"; }

Row run_point(const Point& point, const Runner& runner, const std::atomic<bool>* cancel) {
  Row row;
  row.index = point.index;
  row.columns = point.columns;
  row.hash = point.hash;
  if (!point.spec) {
    row.status = "invalid";
    row.message = point.problem ? (point.problem->detail.empty() ? point.problem->title : point.problem->detail)
                                : "invalid request";
    return row;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    RunHooks hooks;
    hooks.cancel = cancel;
    hooks.keep_samples = false;
    RunResult result = runner ? runner(*point.spec, hooks) : simulate(*point.spec, hooks);
    row.status = to_string(result.status);
    row.message = result.message;
    result.samples.clear();
    result.samples.shrink_to_fit();
    row.result = std::move(result);
  } catch (const std::exception& e) {
    row.status = "error";
    row.message = e.what();
  } catch (...) {
    row.status = "error";
    row.message = "unknown exception";
  }
  row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

// The one cost of a run known before it runs is its model's size (a 20-link snake's evaluations
// cost several times a 5-link one's). With the longest runs last, one core finishes them alone
// while the others idle (docs/benchmarks.md, issue 14 goal 4: an 81-run snake sweep at --jobs 2
// took 4.25 s in grid order, against 3.35 s of work per core).
void start_larger_models_first(std::vector<const Point*>& todo) {
  std::vector<std::pair<int, const Point*>> sized;  // an invalid point has no model and takes no time: -1
  sized.reserve(todo.size());
  for (const Point* p : todo) sized.emplace_back(p->spec ? robot_type(p->spec->robot).state_size(*p->spec) : -1, p);
  std::stable_sort(sized.begin(), sized.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = sized[i].second;
}

SweepSummary run_sweep(const std::vector<Point>& points, const SweepOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  SweepSummary summary;
  summary.total = points.size();

  std::vector<const Point*> todo;
  todo.reserve(points.size());
  for (const Point& p : points) {
    if (options.skip_hashes.count(p.hash)) ++summary.skipped;
    else todo.push_back(&p);
  }
  unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(todo.size(), 1)));
  summary.jobs = jobs;
  if (jobs > 1) start_larger_models_first(todo);

  std::mutex mutex;
  std::condition_variable wake;
  std::size_t next = 0, running = 0, finished_workers = 0;
  bool stop = false;  // cancellation seen or on_row threw
  std::exception_ptr sink_error;
  auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };

  auto worker = [&] {
    for (;;) {
      const Point* p = nullptr;
      {
        std::lock_guard lock(mutex);
        if (!stop && cancelled()) stop = true;
        if (stop || next >= todo.size()) break;
        p = todo[next++];
        ++running;
      }
      Row row = run_point(*p, options.runner, options.cancel);
      std::lock_guard lock(mutex);
      --running;
      if (row.status == "cancelled") {
        ++summary.interrupted;
        continue;
      }
      if (stop && sink_error) continue;  // the output is gone; drop the row
      try {
        if (options.on_row) options.on_row(row);
        ++summary.done;
        if (row_failed(row.status)) ++summary.failed;
      } catch (...) {
        sink_error = std::current_exception();
        stop = true;
      }
    }
    std::lock_guard lock(mutex);
    ++finished_workers;
    wake.notify_all();
  };

  auto snapshot = [&](bool finished) {
    Progress pr;
    pr.total = summary.total;
    pr.skipped = summary.skipped;
    pr.done = summary.done;
    pr.failed = summary.failed;
    pr.running = running;
    pr.elapsed_s = std::chrono::duration<double>(clock::now() - t0).count();
    pr.runs_per_s = pr.elapsed_s > 0 ? static_cast<double>(pr.done) / pr.elapsed_s : 0.0;
    const std::size_t remaining = summary.total - summary.skipped - summary.done;
    if (pr.runs_per_s > 0) pr.eta_s = static_cast<double>(remaining) / pr.runs_per_s;
    pr.finished = finished;
    return pr;
  };

  std::vector<std::thread> threads;
  if (!todo.empty()) {
    threads.reserve(jobs);
    for (unsigned i = 0; i < jobs; ++i) threads.emplace_back(worker);
  }
  {
    std::unique_lock lock(mutex);
    const auto interval = std::chrono::duration<double>(std::max(0.01, options.progress_interval_s));
    while (finished_workers < threads.size()) {
      wake.wait_for(lock, std::chrono::duration_cast<clock::duration>(interval));
      if (finished_workers < threads.size() && options.on_progress) {
        const Progress pr = snapshot(false);
        lock.unlock();
        options.on_progress(pr);
        lock.lock();
      }
    }
  }
  for (auto& t : threads) t.join();
  summary.not_started = todo.size() - next;
  summary.cancelled = summary.interrupted > 0 || summary.not_started > 0;
  summary.wall_time_s = std::chrono::duration<double>(clock::now() - t0).count();
  if (options.on_progress) options.on_progress(snapshot(true));
  if (sink_error) std::rethrow_exception(sink_error);
  return summary;
}

}  // namespace eelab::sweep
