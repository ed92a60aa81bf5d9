// The worker pool (server/run_manager.hpp): bounded queue, cancellation, shutdown.
#include "server/run_manager.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>

#include "tests/support/run_specs.hpp"

using namespace eelab;
using namespace eelab::server;

using eelab::test::quick_run;
using eelab::test::slow_run;

namespace {
struct Recorder {
  std::mutex m;
  std::condition_variable cv;
  std::map<std::string, RunStatus> finished;
  std::set<std::string> cancelled_queued;
  RunCallbacks callbacks() {
    return {nullptr,
            [this](const std::string& id, const RunSpec&, const RunResult& r) {
              std::lock_guard l(m);
              finished[id] = r.status;
              cv.notify_all();
            },
            [this](const std::string& id) {
              std::lock_guard l(m);
              cancelled_queued.insert(id);
              cv.notify_all();
            }};
  }
  bool wait_for(std::size_t n) {
    std::unique_lock l(m);
    return cv.wait_for(l, std::chrono::seconds(30), [&] { return finished.size() >= n; });
  }
};
}  // namespace

TEST(RunManager, RunsJobsAndBoundsTheQueue) {
  Recorder rec;
  RunManager mgr(1, 2, rec.callbacks());
  EXPECT_EQ(mgr.submit("slow", slow_run()), SubmitResult::accepted);
  // Wait until the worker picked it up, then fill the queue (limit 2).
  for (int i = 0; i < 1000 && mgr.running() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(mgr.submit("q1", quick_run()), SubmitResult::accepted);
  EXPECT_EQ(mgr.submit("q2", quick_run()), SubmitResult::accepted);
  EXPECT_EQ(mgr.submit("q3", quick_run()), SubmitResult::queue_full);  // the caller answers 503
  EXPECT_TRUE(mgr.cancel("q2"));                                       // queued → cancelled without running
  EXPECT_TRUE(mgr.cancel("slow"));                                     // running → cancel flag
  ASSERT_TRUE(rec.wait_for(2));
  EXPECT_EQ(rec.finished["slow"], RunStatus::cancelled);
  EXPECT_EQ(rec.finished["q1"], RunStatus::completed);
  EXPECT_EQ(rec.cancelled_queued.count("q2"), 1u);
  EXPECT_FALSE(mgr.cancel("nope"));
}

TEST(RunManager, ShutdownCancelsRunningAndQueued) {
  Recorder rec;
  RunManager mgr(1, 10, rec.callbacks());
  mgr.submit("slow", slow_run());
  mgr.submit("later", quick_run());
  for (int i = 0; i < 1000 && mgr.running() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  mgr.shutdown(false);
  EXPECT_EQ(rec.finished["slow"], RunStatus::cancelled);
  EXPECT_EQ(rec.cancelled_queued.count("later"), 1u);
  EXPECT_EQ(mgr.submit("after", quick_run()), SubmitResult::stopping);
}
