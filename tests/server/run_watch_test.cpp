// server/run_watch.hpp on a SQLite store: a watched run's status changes reach its callback
// (running, then the end, then nothing more), a dropped token stops the calls, and the slow poll
// finds a change that no event announced (a second store object on the same file writes it:
// its events go to its own subscribers only).
#include "server/run_watch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "../db/db_test_util.hpp"

namespace {

using namespace std::chrono_literals;
using eelab::db::RunState;

struct Seen {
  std::mutex m;
  std::condition_variable cv;
  std::vector<RunState> statuses;
  void add(RunState s) {
    std::lock_guard lock(m);
    statuses.push_back(s);
    cv.notify_all();
  }
  bool wait_for_size(std::size_t n, std::chrono::milliseconds limit) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, limit, [&] { return statuses.size() >= n; });
  }
  bool wait_for_end(std::chrono::milliseconds limit) {  // until the last status seen is terminal
    std::unique_lock lock(m);
    return cv.wait_for(lock, limit, [&] { return !statuses.empty() && eelab::db::is_terminal(statuses.back()); });
  }
};

eelab::db::FinishRun completed() {
  eelab::db::FinishRun f;
  f.status = RunState::completed;
  f.result_json = eelab::db::test::result_doc(1, 2, 3, 0.5, 4, 0.5, 1e-9).dump();
  return f;
}

TEST(RunWatch, EventsReachTheWatcherUntilTheRunEnds) {
  eelab::db::test::TempDir dir;
  auto store = eelab::db::SqliteStore::open(dir.file("watch.db"));
  eelab::server::RunWatch watch(store, std::chrono::minutes(10));  // only events can explain a call
  const auto run = store.create_run(eelab::db::test::new_run(eelab::db::test::snake_request()));
  Seen seen;
  auto token = watch.watch(run.id, RunState::queued, [&](const eelab::db::RunRecord& r) { seen.add(r.status); });
  EXPECT_EQ(watch.watched(), 1u);
  store.mark_running(run.id).get();
  ASSERT_TRUE(seen.wait_for_size(1, 10s));
  store.finish_run(run.id, completed()).get();
  ASSERT_TRUE(seen.wait_for_size(2, 10s));
  EXPECT_EQ(seen.statuses, (std::vector<RunState>{RunState::running, RunState::completed}));
  EXPECT_EQ(watch.watched(), 0u) << "a run that has ended is no longer watched";
  EXPECT_GE(watch.events(), 2u);
}

TEST(RunWatch, ADroppedTokenStopsTheCalls) {
  eelab::db::test::TempDir dir;
  auto store = eelab::db::SqliteStore::open(dir.file("watch.db"));
  eelab::server::RunWatch watch(store, std::chrono::minutes(10));
  const auto run = store.create_run(eelab::db::test::new_run(eelab::db::test::snake_request()));
  Seen seen;
  auto token = watch.watch(run.id, RunState::queued, [&](const eelab::db::RunRecord& r) { seen.add(r.status); });
  token.reset();
  EXPECT_EQ(watch.watched(), 0u);
  store.mark_running(run.id).get();
  EXPECT_FALSE(seen.wait_for_size(1, 300ms));
}

TEST(RunWatch, TheSlowPollFindsAChangeNoEventAnnounced) {
  eelab::db::test::TempDir dir;
  eelab::db::StoreOptions shared;
  shared.exclusive = false;  // two store objects on one file: each hears only its own writes
  auto watched_store = eelab::db::SqliteStore::open(dir.file("watch.db"), shared);
  auto writer = eelab::db::SqliteStore::open(dir.file("watch.db"), shared);
  eelab::server::RunWatch watch(watched_store, 200ms);
  const auto run = writer.create_run(eelab::db::test::new_run(eelab::db::test::snake_request()));
  Seen seen;
  auto token = watch.watch(run.id, RunState::queued, [&](const eelab::db::RunRecord& r) { seen.add(r.status); });
  writer.mark_running(run.id).get();
  writer.finish_run(run.id, completed()).get();
  // The watch reads the run once when it starts, which may fall between the two writes (then it
  // reports running first); the end itself can only come from the poll.
  ASSERT_TRUE(seen.wait_for_end(10s)) << "the poll (every 200 ms) did not find the end";
  const std::vector<RunState> both{RunState::running, RunState::completed}, end{RunState::completed};
  EXPECT_TRUE(seen.statuses == both || seen.statuses == end) << seen.statuses.size() << " statuses";
  EXPECT_EQ(watch.events(), 0u) << "no event came from the other store object";
}

}  // namespace
