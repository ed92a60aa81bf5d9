// Run store under real faults (issue 11, items 7 and 8): the write lock held by another
// connection past busy_timeout, a store at its size limit, a value over SQLite's length limit,
// and a second open of the same store (in this process and in another one). Real SQLite files
// under /tmp; no mocks. Every wait is bounded.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "db/internal/sqlite.hpp"
#include "db_test_util.hpp"

namespace eelab::db::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

FinishRun completed_with_samples(std::size_t rows) {
  FinishRun f;
  f.status = RunState::completed;
  f.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  SampleTable t;
  t.columns = {"t_s", "x_m", "y_m", "power_w"};
  t.values.resize(rows * t.columns.size());
  for (std::size_t i = 0; i < t.values.size(); ++i) t.values[i] = 0.001 * static_cast<double>(i);
  f.samples = std::move(t);
  return f;
}

// Status and message of a run as the file holds them (a connection of its own, not the store's).
std::pair<std::string, std::string> stored(const std::string& path, const std::string& id) {
  sql::Connection c(path, SQLITE_OPEN_READONLY);
  sql::Statement s(c, "SELECT status, message FROM runs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return {"(none)", ""};
  return {s.text(0), s.text(1)};
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

class StoreFaultTest : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("runs.db");
};

// Another connection holds BEGIN IMMEDIATE while a run ends: the finish fails after busy_timeout,
// the run reads failed at once (kept in memory), and the failure is written when the lock goes.
TEST_F(StoreFaultTest, WriteLockHeldPastTheBusyTimeoutFailsTheRunAndIsWrittenLater) {
  StoreOptions o = fast_options();
  o.busy_timeout = 200ms;
  o.retry_interval = 100ms;
  auto store = SqliteStore::open(path, o);
  const auto done = store.create_run(new_run(snake_request()));
  store.finish_run(done.id, completed_with_samples(10)).get();
  const auto run = store.create_run(new_run(snake_request()));
  store.mark_running(run.id).get();

  sql::Connection other(path, SQLITE_OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  auto fut = store.finish_run(run.id, completed_with_samples(100));
  try {
    fut.get();
    FAIL() << "the finish succeeded while another connection held the write lock";
  } catch (const DatabaseError& e) {
    EXPECT_TRUE(e.busy()) << e.what();
  }
  // What a client reads now: failed, with the reason; the file still says running.
  const auto now = store.get_run(run.id);
  ASSERT_TRUE(now);
  EXPECT_EQ(now->status, RunState::failed);
  EXPECT_NE(now->message.find("ended completed but its result could not be stored"), std::string::npos) << now->message;
  EXPECT_NE(now->message.find("write lock"), std::string::npos) << now->message;
  EXPECT_TRUE(now->finished_at);
  EXPECT_FALSE(now->result_json);
  EXPECT_EQ(stored(path, run.id).first, "running");
  EXPECT_EQ(store.writer_stats().unrecorded, 1u);
  // The list shows it the same way.
  RunQuery q;
  q.limit = 10;
  bool listed = false;
  for (const auto& r : store.list_runs(q).items)
    if (r.id == run.id) listed = r.status == RunState::failed && r.message == now->message;
  EXPECT_TRUE(listed);
  // The server's other writes fail the same way meanwhile (and are not acknowledged).
  EXPECT_THROW(store.create_run(new_run(snake_request())), DatabaseError);

  other.exec("COMMIT");
  ASSERT_TRUE(wait_for([&] { return store.writer_stats().unrecorded == 0; }, 10s));
  const auto [status, message] = stored(path, run.id);
  EXPECT_EQ(status, "failed");
  EXPECT_EQ(message, now->message);
  EXPECT_EQ(store.get_run(run.id)->finished_at, now->finished_at);
  // Nothing acknowledged before was touched, and the store takes writes again.
  EXPECT_EQ(store.get_run(done.id)->status, RunState::completed);
  EXPECT_EQ(store.get_samples(done.id)->rows(), 10u);
  EXPECT_NO_THROW(store.create_run(new_run(snake_request())));
  expect_integrity(store);
}

// The process ends while the failure is still only in memory: the next start cancels the run.
TEST_F(StoreFaultTest, AFailureNotYetWrittenWhenTheStoreClosesReadsCancelledAfterRestart) {
  StoreOptions o = fast_options();
  o.busy_timeout = 100ms;
  o.retry_interval = 50ms;
  std::string id;
  {
    std::optional<sql::Connection> other;  // destroyed after the store: the lock outlives it
    auto store = SqliteStore::open(path, o);
    id = store.create_run(new_run(snake_request())).id;
    store.mark_running(id).get();
    other.emplace(path, SQLITE_OPEN_READWRITE);
    other->exec("BEGIN IMMEDIATE");
    EXPECT_THROW(store.finish_run(id, completed_with_samples(5)).get(), DatabaseError);
    EXPECT_EQ(store.get_run(id)->status, RunState::failed);
  }  // closed with the lock still held: the last retry fails too
  auto store = SqliteStore::open(path, o);
  EXPECT_EQ(store.get_run(id)->status, RunState::running);
  EXPECT_EQ(store.mark_unfinished_as_cancelled().runs, 1);
  EXPECT_EQ(store.get_run(id)->status, RunState::cancelled);
}

// A sweep's final status under the same lock: shown at once, written when the lock goes.
TEST_F(StoreFaultTest, ASweepsFinalStatusIsKeptAndWrittenWhenTheLockGoes) {
  StoreOptions o = fast_options();
  o.busy_timeout = 200ms;
  o.retry_interval = 100ms;
  auto store = SqliteStore::open(path, o);
  NewSweep ns;
  ns.spec_json = R"({"base":{},"axes":[]})";
  ns.total = 4;
  ns.status = SweepState::running;
  const auto sweep = store.create_sweep(ns);
  sql::Connection other(path, SQLITE_OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  SweepUpdate fin;
  fin.status = SweepState::failed;
  fin.message = "failed: a point could not be stored";
  EXPECT_THROW(store.update_sweep(sweep.id, fin).get(), DatabaseError);
  EXPECT_EQ(store.get_sweep(sweep.id)->status, SweepState::failed);
  EXPECT_EQ(store.get_sweep(sweep.id)->message, *fin.message);
  EXPECT_EQ(store.list_sweeps(10).front().status, SweepState::failed);
  other.exec("COMMIT");
  ASSERT_TRUE(wait_for([&] { return store.writer_stats().unrecorded == 0; }, 10s));
  sql::Connection c(path, SQLITE_OPEN_READONLY);
  sql::Statement s(c, "SELECT status, message FROM sweeps WHERE id = ?");
  s.bind(1, sweep.id);
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.text(0), "failed");
  EXPECT_EQ(s.text(1), *fin.message);
}

// A store at its size limit (PRAGMA max_page_count): the run's samples do not fit, the run is
// recorded failed without them in the same transaction, and the store goes on.
TEST_F(StoreFaultTest, AFullStoreRecordsTheRunFailedWithoutItsResult) {
  std::int64_t pages = 0;
  std::string done_id;
  {
    auto s = SqliteStore::open(path, fast_options());
    done_id = s.create_run(new_run(snake_request())).id;
    s.finish_run(done_id, completed_with_samples(50)).get();
  }
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    pages = std::get<std::int64_t>(sql::query_value(c, "PRAGMA page_count"));
  }
  StoreOptions o = fast_options();
  o.max_page_count = pages + 20;  // room for small writes, not for 200 000 samples (6.4 MB)
  auto store = SqliteStore::open(path, o);
  const auto run = store.create_run(new_run(snake_request()));
  store.mark_running(run.id).get();
  try {
    store.finish_run(run.id, completed_with_samples(200'000)).get();
    FAIL() << "6.4 MB of samples fit in a store limited to " << pages + 20 << " pages";
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_FULL) << e.what();
  }
  EXPECT_EQ(store.writer_stats().unrecorded, 0u);  // written at once, in place of the result
  const auto [status, message] = stored(path, run.id);
  EXPECT_EQ(status, "failed");
  EXPECT_NE(message.find("full"), std::string::npos) << message;
  const auto rec = store.get_run(run.id);
  EXPECT_FALSE(rec->result_json);
  EXPECT_EQ(rec->sample_rows, 0);
  EXPECT_FALSE(rec->summary.distance_m);
  EXPECT_EQ(store.writer_stats().lost_results, 1u);
  EXPECT_EQ(store.get_run(done_id)->status, RunState::completed);
  EXPECT_EQ(store.get_samples(done_id)->rows(), 50u);
  const auto next = store.create_run(new_run(snake_request()));  // small writes still fit
  FinishRun small;
  small.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  EXPECT_NO_THROW(store.finish_run(next.id, small).get());
  expect_integrity(store);
}

// A value over SQLite's length limit (SQLITE_TOOBIG): the same.
TEST_F(StoreFaultTest, AValueOverTheLengthLimitRecordsTheRunFailed) {
  StoreOptions o = fast_options();
  o.max_value_bytes = 100'000;
  auto store = SqliteStore::open(path, o);
  const auto run = store.create_run(new_run(snake_request()));
  try {
    store.finish_run(run.id, completed_with_samples(10'000)).get();  // 320 000 bytes of samples
    FAIL() << "a 320 kB blob passed a 100 kB limit";
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_TOOBIG) << e.what();
  }
  const auto rec = store.get_run(run.id);
  EXPECT_EQ(rec->status, RunState::failed);
  EXPECT_NE(rec->message.find("larger than the store's limit"), std::string::npos) << rec->message;
  EXPECT_EQ(stored(path, run.id).first, "failed");
  expect_integrity(store);
}

// A finish that conflicts (the run has already ended) changes nothing and keeps nothing.
TEST_F(StoreFaultTest, AConflictingFinishKeepsTheFirstRecord) {
  auto store = SqliteStore::open(path, fast_options());
  const auto run = store.create_run(new_run(snake_request()));
  store.finish_run(run.id, completed_with_samples(3)).get();
  EXPECT_THROW(store.finish_run(run.id, completed_with_samples(4)).get(), ConflictError);
  EXPECT_EQ(store.writer_stats().unrecorded, 0u);
  EXPECT_EQ(store.get_run(run.id)->status, RunState::completed);
  EXPECT_EQ(store.get_samples(run.id)->rows(), 3u);
}

// --- one process per store (item 8) -------------------------------------------------------------
TEST_F(StoreFaultTest, ASecondOpenOfTheSameStoreIsRefusedAndChangesNothing) {
  auto first = SqliteStore::open(path, fast_options());
  const auto run = first.create_run(new_run(snake_request()));
  first.mark_running(run.id).get();
  first.flush();
  const std::string db_before = read_bytes(path), wal_before = read_bytes(path + "-wal");
  try {
    auto second = SqliteStore::open(path, fast_options());
    FAIL() << "a second store opened on " << path;
  } catch (const OpenError& e) {
    EXPECT_EQ(e.reason(), OpenError::Reason::locked);
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ".lock"), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(getpid())), std::string::npos) << what;
  }
  EXPECT_EQ(read_bytes(path), db_before);
  EXPECT_EQ(read_bytes(path + "-wal"), wal_before);
  EXPECT_EQ(first.get_run(run.id)->status, RunState::running);
}

TEST_F(StoreFaultTest, TheLockGoesWithTheStoreAndWithAKilledProcess) {
  { auto a = SqliteStore::open(path, fast_options()); }
  EXPECT_NO_THROW({ auto b = SqliteStore::open(path, fast_options()); });  // released on close

  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child holds the store until it is killed
    close(ready[0]);
    try {
      auto s = SqliteStore::open(path, fast_options());
      if (write(ready[1], "k", 1) != 1) _exit(3);
      for (int i = 0; i < 300; ++i) std::this_thread::sleep_for(100ms);  // 30 s at most
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(ready[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  close(ready[0]);
  try {
    auto s = SqliteStore::open(path, fast_options());
    ADD_FAILURE() << "opened while another process holds the store";
  } catch (const OpenError& e) {
    EXPECT_EQ(e.reason(), OpenError::Reason::locked);
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(pid)), std::string::npos) << e.what();
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_NO_THROW({ auto s = SqliteStore::open(path, fast_options()); });  // kill -9 released it
}

}  // namespace
}  // namespace eelab::db::test
