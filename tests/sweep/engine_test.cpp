// The engine: every point once, rows never delivered concurrently, failures as rows, skipping
// (resume), cancellation keeping the finished rows, progress from the calling thread.
// Most tests use a stand-in runner whose result is a known function of the request, so the
// expected values do not depend on the physics; one test runs the real simulator in parallel
// against serial runs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "api/presets.hpp"
#include "sweep/engine.hpp"
#include "sweep/row_io.hpp"

using namespace eelab::sweep;
using eelab::RunHooks;
using eelab::RunResult;
using eelab::RunSpec;
using eelab::RunStatus;
using nlohmann::json;

namespace {

std::vector<Point> snake_points(const std::vector<std::string>& axes, json base = eelab::api::preset_snake()) {
  SweepSpec s;
  s.base = std::move(base);
  for (const auto& a : axes) s.axes.push_back(parse_axis(a));
  return expand(s);
}

// A completed "run" whose energy is α and whose time is δ: an independent expected value.
RunResult fake(const RunSpec& spec) {
  RunResult r;
  r.status = RunStatus::completed;
  r.message = "fake";
  r.energy_j = spec.snake.gait.alpha_deg;
  r.time_s = spec.snake.gait.delta_deg;
  r.distance_m = 4;
  r.cot = r.energy_j / 10;
  return r;
}

json fast_base() {
  json b = eelab::api::preset_snake();
  b["solver"]["rtol"] = 1e-5;
  b["solver"]["atol"] = 1e-5;
  b["output"]["rate_hz"] = 0;
  return b;
}

}  // namespace

TEST(Engine, EveryPointOnceRowsSerialized) {
  const auto points = snake_points({"gait.alpha_deg=1:50:1"});
  std::atomic<int> in_row{0};
  std::atomic<int> calls{0};
  bool overlapped = false;
  std::vector<Row> rows;
  SweepOptions opt;
  opt.jobs = 4;
  opt.runner = [&](const RunSpec& s, const RunHooks&) {
    ++calls;
    return fake(s);
  };
  opt.on_row = [&](const Row& r) {
    if (++in_row > 1) overlapped = true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    rows.push_back(r);
    --in_row;
  };
  const auto summary = run_sweep(points, opt);
  EXPECT_FALSE(overlapped);
  EXPECT_EQ(calls.load(), 50);
  EXPECT_EQ(summary.done, 50u);
  EXPECT_EQ(summary.jobs, 4u);
  EXPECT_FALSE(summary.cancelled);
  std::set<std::size_t> indices;
  for (const Row& r : rows) {
    indices.insert(r.index);
    EXPECT_EQ(r.status, "completed");
    ASSERT_TRUE(r.result);
    // α of this point is its index + 1 (the axis 1:50:1).
    EXPECT_EQ(r.result->energy_j, static_cast<double>(r.index + 1));
    EXPECT_EQ(r.hash, points[r.index].hash);
  }
  EXPECT_EQ(indices.size(), 50u);
}

TEST(Engine, ParallelRealRunsEqualSerialRuns) {
  const auto points = snake_points({"links=3,4", "gait.alpha_deg=20,40"}, fast_base());
  std::mutex m;
  std::map<std::size_t, Row> rows;
  SweepOptions opt;
  opt.jobs = 2;
  opt.on_row = [&](const Row& r) { rows[r.index] = r; };
  run_sweep(points, opt);
  ASSERT_EQ(rows.size(), 4u);
  for (const Point& p : points) {
    const RunResult serial = eelab::simulate(*p.spec);
    const Row& r = rows.at(p.index);
    ASSERT_EQ(r.status, "completed");
    // Runs are independent: the same request gives the same numbers on any thread.
    EXPECT_EQ(r.result->energy_j, serial.energy_j);
    EXPECT_EQ(r.result->time_s, serial.time_s);
    EXPECT_EQ(r.result->stats.steps, serial.stats.steps);
  }
}

TEST(Engine, FailedRunsAreRowsNotTheEnd) {
  const auto points = snake_points({"gait.alpha_deg=10,20,30,40"});
  std::vector<Row> rows;
  SweepOptions opt;
  opt.jobs = 2;
  opt.runner = [](const RunSpec& s, const RunHooks&) {
    if (s.snake.gait.alpha_deg == 20) throw std::runtime_error("boom at 20");
    RunResult r = fake(s);
    if (s.snake.gait.alpha_deg == 30) {
      r.status = RunStatus::diverged;
      r.message = "state became non-finite";
    }
    return r;
  };
  std::mutex m;
  opt.on_row = [&](const Row& r) { rows.push_back(r); };
  const auto summary = run_sweep(points, opt);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(summary.failed, 2u);
  std::map<double, Row> by_alpha;
  for (const Row& r : rows) by_alpha[points[r.index].spec->snake.gait.alpha_deg] = r;
  EXPECT_EQ(by_alpha[10].status, "completed");
  EXPECT_EQ(by_alpha[20].status, "error");
  EXPECT_EQ(by_alpha[20].message, "boom at 20");
  EXPECT_FALSE(by_alpha[20].result);
  EXPECT_EQ(by_alpha[30].status, "diverged");
  EXPECT_EQ(by_alpha[30].message, "state became non-finite");
  EXPECT_EQ(by_alpha[40].status, "completed");
}

TEST(Engine, RealDivergedRunIsARow) {
  // rk45 with a budget of 10 steps cannot reach 4 m: the run fails, the sweep goes on.
  json base = fast_base();
  base["solver"]["method"] = "rk45";
  const auto points = snake_points({"solver.max_steps=10,20000000"}, base);
  std::map<std::size_t, Row> rows;
  SweepOptions opt;
  opt.on_row = [&](const Row& r) { rows[r.index] = r; };
  const auto summary = run_sweep(points, opt);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, "diverged");
  EXPECT_NE(rows[0].message.find("maximum number of steps"), std::string::npos) << rows[0].message;
  EXPECT_EQ(rows[1].status, "completed");
  EXPECT_EQ(summary.failed, 1u);
}

TEST(Engine, InvalidPointIsARowWhenNotFailingFast) {
  const auto points = snake_points({"gait.alpha_deg=30,200"});
  std::atomic<int> calls{0};
  std::map<std::size_t, Row> rows;
  SweepOptions opt;
  opt.runner = [&](const RunSpec& s, const RunHooks&) {
    ++calls;
    return fake(s);
  };
  opt.on_row = [&](const Row& r) { rows[r.index] = r; };
  run_sweep(points, opt);
  EXPECT_EQ(calls.load(), 1);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].status, "invalid");
  EXPECT_NE(rows[1].message.find("gait.alpha_deg"), std::string::npos) << rows[1].message;
}

TEST(Engine, SkipsHashesAlreadyDone) {
  const auto points = snake_points({"gait.alpha_deg=1:20:1"});
  SweepOptions opt;
  for (std::size_t i = 0; i < 20; i += 2) opt.skip_hashes.insert(points[i].hash);
  std::set<std::size_t> ran;
  std::mutex m;
  opt.runner = [](const RunSpec& s, const RunHooks&) { return fake(s); };
  opt.on_row = [&](const Row& r) { ran.insert(r.index); };
  const auto summary = run_sweep(points, opt);
  EXPECT_EQ(summary.skipped, 10u);
  EXPECT_EQ(summary.done, 10u);
  for (std::size_t i : ran) EXPECT_EQ(i % 2, 1u);
}

TEST(Engine, CancelBetweenRunsKeepsFinishedRows) {
  const auto points = snake_points({"gait.alpha_deg=1:10:1"});
  std::atomic<bool> cancel{false};
  std::vector<Row> rows;
  SweepOptions opt;
  opt.jobs = 1;
  opt.cancel = &cancel;
  opt.runner = [](const RunSpec& s, const RunHooks&) { return fake(s); };
  opt.on_row = [&](const Row& r) {
    rows.push_back(r);
    if (rows.size() == 3) cancel = true;
  };
  const auto summary = run_sweep(points, opt);
  EXPECT_TRUE(summary.cancelled);
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_EQ(summary.done, 3u);
  EXPECT_EQ(summary.not_started, 7u);
  EXPECT_EQ(summary.interrupted, 0u);
}

TEST(Engine, CancelInFlightGivesNoRowForTheInterruptedRun) {
  const auto points = snake_points({"gait.alpha_deg=1:10:1"});
  std::atomic<bool> cancel{false};
  std::atomic<int> calls{0}, blocking{0};
  std::vector<Row> rows;
  SweepOptions opt;
  opt.jobs = 2;
  opt.cancel = &cancel;
  // Call 1 finishes once call 2 is under way; call 2 (and any later) runs until cancelled.
  // Waits are bounded (20 s) so that a broken engine fails the test instead of hanging it.
  auto wait_for = [](auto done) {
    const auto t0 = std::chrono::steady_clock::now();
    while (!done() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  opt.runner = [&](const RunSpec& s, const RunHooks& hooks) {
    if (++calls == 1) {
      wait_for([&] { return blocking.load() > 0; });
      return fake(s);
    }
    ++blocking;
    wait_for([&] { return hooks.cancel->load(); });
    RunResult r = fake(s);
    if (hooks.cancel->load()) {
      r.status = RunStatus::cancelled;
      r.message = "cancelled";
    }
    return r;
  };
  opt.on_row = [&](const Row& r) {
    rows.push_back(r);
    cancel = true;  // Ctrl-C after the first finished run
  };
  const auto summary = run_sweep(points, opt);
  EXPECT_TRUE(summary.cancelled);
  ASSERT_EQ(rows.size(), 1u);  // the finished run is kept ...
  EXPECT_EQ(rows[0].status, "completed");
  EXPECT_EQ(summary.interrupted, 1u);  // ... the one in flight gives no row
  EXPECT_EQ(summary.not_started, 8u);
  EXPECT_EQ(calls.load(), 2);
}

TEST(Engine, RealRunObservesCancellation) {
  // A long real run (10 km to swim, minutes of computing) stops when the flag is set.
  json base = fast_base();
  base["stop"]["distance_m"] = 1e4;
  base["stop"]["max_time_s"] = 1e6;
  const auto points = snake_points({"gait.pattern=eel"}, base);
  std::atomic<bool> cancel{false};
  std::vector<Row> rows;
  SweepOptions opt;
  opt.cancel = &cancel;
  opt.on_row = [&](const Row& r) { rows.push_back(r); };
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = run_sweep(points, opt);
  stopper.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(summary.cancelled);
  EXPECT_TRUE(rows.empty());
  EXPECT_EQ(summary.interrupted, 1u);
  EXPECT_LT(s, 5.0);  // not a speed test: the run must not have gone on to the end
}

TEST(Engine, ProgressFromCallingThreadEndsFinished) {
  const auto points = snake_points({"gait.alpha_deg=1:30:1"});
  const auto me = std::this_thread::get_id();
  std::vector<Progress> seen;
  bool other_thread = false;
  SweepOptions opt;
  opt.jobs = 2;
  opt.progress_interval_s = 0.01;
  opt.runner = [](const RunSpec& s, const RunHooks&) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return fake(s);
  };
  opt.on_progress = [&](const Progress& p) {
    if (std::this_thread::get_id() != me) other_thread = true;
    seen.push_back(p);
  };
  run_sweep(points, opt);
  EXPECT_FALSE(other_thread);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(seen.back().finished);
  EXPECT_EQ(seen.back().done, 30u);
  EXPECT_EQ(seen.back().total, 30u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].done, seen[i - 1].done);
}

TEST(Engine, ResumeFromAPartlyWrittenFileRunsOnlyTheRest) {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / ("eelab_resume_test_" + std::to_string(::getpid()) + ".csv");
  const auto points = snake_points({"links=5,10", "gait.alpha_deg=10,20,30"});
  const std::vector<std::string> labels{"links", "gait.alpha_deg"};
  std::atomic<int> calls{0};
  auto sweep_into = [&](bool resume) {
    ExistingRows ex = resume ? read_existing_rows(file.string(), OutputFormat::csv) : ExistingRows{};
    if (ex.torn_tail) fs::resize_file(file, ex.complete_bytes);
    std::ofstream out(file, ex.exists ? std::ios::app : std::ios::trunc);
    auto writer = make_row_writer(out, OutputFormat::csv, labels, !ex.exists || ex.header.empty());
    SweepOptions opt;
    opt.jobs = 2;
    opt.skip_hashes = ex.done;
    opt.runner = [&](const RunSpec& s, const RunHooks&) {
      ++calls;
      return fake(s);
    };
    opt.on_row = [&](const Row& r) { writer->write(r); };
    return run_sweep(points, opt);
  };
  sweep_into(false);
  EXPECT_EQ(calls.load(), 6);
  // A rerun finds every row and runs nothing.
  calls = 0;
  auto summary = sweep_into(true);
  EXPECT_EQ(calls.load(), 0);
  EXPECT_EQ(summary.skipped, 6u);
  // Cut the file after the header, two full rows and half a row (a run killed while writing).
  std::string text;
  {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::size_t cut = 0;
  for (int nl = 0; nl < 3; ++nl) cut = text.find('\n', cut) + 1;
  {
    std::ofstream out(file, std::ios::trunc);
    out << text.substr(0, cut + 10);
  }
  calls = 0;
  summary = sweep_into(true);
  EXPECT_EQ(calls.load(), 4);
  EXPECT_EQ(summary.skipped, 2u);
  // The file now holds each point exactly once.
  const auto ex = read_existing_rows(file.string(), OutputFormat::csv);
  EXPECT_FALSE(ex.torn_tail);
  EXPECT_EQ(ex.rows, 6u);
  EXPECT_EQ(ex.header, csv_header(labels));
  std::set<std::string> want;
  for (const auto& p : points) want.insert(p.hash);
  EXPECT_EQ(std::set<std::string>(ex.done.begin(), ex.done.end()), want);
  fs::remove(file);
}

// The order the workers take points in (sweep/engine.hpp): larger models first, grid order
// within a size, invalid points last. Only the order of the state sizes is assumed here (more
// links, more states), not their values.
TEST(Engine, WorkersStartTheLargerModelsFirst) {
  auto points = snake_points({"links=5,20,10", "gait.alpha_deg=10,20"});
  points.push_back(make_point(points.size(), {}, json{{"robot", "snake"}, {"snake", {{"links", 1}}}}));  // invalid
  ASSERT_FALSE(points.back().spec);
  std::vector<const Point*> todo;
  for (const Point& p : points) todo.push_back(&p);
  start_larger_models_first(todo);
  std::vector<std::pair<int, double>> order;  // (links, α) as taken
  for (const Point* p : todo)
    if (p->spec) order.emplace_back(p->spec->snake.params.links, p->spec->snake.gait.alpha_deg);
  const std::vector<std::pair<int, double>> want = {{20, 10}, {20, 20}, {10, 10}, {10, 20}, {5, 10}, {5, 20}};
  EXPECT_EQ(order, want);
  EXPECT_EQ(todo.back(), &points.back()) << "the invalid point last";
}

// And run_sweep takes them in that order: with two workers and a runner that records each start,
// every 20-link run starts before any 5-link one (the runs take 20 ms, so a worker cannot race
// ahead by more than the point it holds).
TEST(Engine, ParallelSweepStartsLargerModelsFirst) {
  const auto points = snake_points({"links=5,20", "gait.alpha_deg=10,20,30"});
  std::mutex m;
  std::condition_variable next_started;
  std::vector<int> started;
  SweepOptions opt;
  opt.jobs = 2;
  // A run ends only once the run after it has started (or 10 s passed: a broken engine fails
  // instead of hanging). A thread then takes its next point only after the other thread has
  // recorded the point it took, so the record is the order in which the points were taken, however
  // the threads are scheduled (a 20 ms sleep here failed once on a loaded machine).
  opt.runner = [&](const RunSpec& s, const RunHooks&) {
    std::unique_lock lock(m);
    started.push_back(s.snake.params.links);
    next_started.notify_all();
    const std::size_t until = std::min<std::size_t>(started.size() + 1, points.size());
    next_started.wait_for(lock, std::chrono::seconds(10), [&] { return started.size() >= until; });
    return fake(s);
  };
  EXPECT_EQ(run_sweep(points, opt).done, 6u);
  EXPECT_EQ(started, (std::vector<int>{20, 20, 20, 5, 5, 5}));
}
