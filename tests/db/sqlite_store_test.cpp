// Run store: writes, reads, errors, state rules, durability across a crash, concurrency.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "db/internal/sqlite.hpp"
#include "db/summary.hpp"
#include "db_test_util.hpp"

namespace eelab::db::test {
namespace {

using nlohmann::json;

class SqliteStoreTest : public ::testing::Test {
 protected:
  void SetUp() override { store.emplace(SqliteStore::open(path, fast_options())); }
  void TearDown() override {
    if (!store) store.emplace(SqliteStore::open(path, fast_options()));
    store->flush();
    expect_integrity(*store);
    store.reset();
  }
  void reopen(StoreOptions o = fast_options()) {
    store.reset();
    store.emplace(SqliteStore::open(path, o));
  }
  std::int64_t raw_count(const std::string& sql_text) {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    const auto v = sql::query_value(c, sql_text.c_str());
    return std::get<std::int64_t>(v);
  }

  TempDir dir;
  std::string path = dir.file("runs.db");
  std::optional<SqliteStore> store;
};

TEST_F(SqliteStoreTest, CreateGetFinishRoundTripKeepsDocumentsByteIdentical) {
  const json req = snake_request(12, "eel", 35.5, 90, 30, 2.5, "adams", 1e-7);
  NewRun in = new_run(req, {"paper", "eel"}, "first try");
  in.request_json = "{ \"robot\" : \"snake\",\n  \"snake\": {\"links\": 12} }";  // as sent, odd spacing
  in.idempotency_key = "key-1";
  const auto created_at = parse_utc("2024-05-01T10:00:00.125Z").value();
  in.created_at = created_at;
  const RunRecord made = store->create_run(in);
  EXPECT_EQ(made.id.size(), 26u);
  EXPECT_EQ(made.status, RunState::queued);
  EXPECT_EQ(made.created_at, "2024-05-01T10:00:00.125Z");

  auto got = store->get_run(made.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->robot, "snake");
  EXPECT_EQ(got->status, RunState::queued);
  EXPECT_EQ(got->request_json, in.request_json);
  EXPECT_EQ(got->normalized_request_json, in.normalized_request_json);
  EXPECT_EQ(got->tags, (std::vector<std::string>{"paper", "eel"}));
  EXPECT_EQ(got->note, "first try");
  EXPECT_EQ(got->idempotency_key, "key-1");
  EXPECT_EQ(got->summary.links, 12);
  EXPECT_EQ(got->summary.pattern, "eel");
  EXPECT_EQ(got->summary.alpha_deg, 35.5);
  EXPECT_EQ(got->summary.gamma_deg, 2.5);
  EXPECT_EQ(got->summary.solver_method, "adams");
  EXPECT_EQ(got->summary.rtol, 1e-7);
  EXPECT_FALSE(got->summary.tau_x_n);
  EXPECT_FALSE(got->summary.cot);
  EXPECT_FALSE(got->result_json);

  store->mark_running(made.id, created_at + std::chrono::seconds(2)).get();
  EXPECT_EQ(store->get_run(made.id)->started_at, "2024-05-01T10:00:02.125Z");

  // Pretty-printed with a trailing newline: stored as given, not re-serialized.
  const std::string result =
      result_doc(4.0, 7.5885, 20.8373, 0.0804946865668708, 2.7459, 0.52711, 3.37e-08).dump(3) + "\n";
  FinishRun fin;
  fin.status = RunState::completed;
  fin.result_json = result;
  fin.finished_at = created_at + std::chrono::seconds(9);
  store->finish_run(made.id, fin).get();

  got = store->get_run(made.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, RunState::completed);
  ASSERT_TRUE(got->result_json);
  EXPECT_EQ(*got->result_json, result);
  EXPECT_EQ(got->finished_at, "2024-05-01T10:00:09.125Z");
  EXPECT_EQ(got->message, "distance reached");
  EXPECT_EQ(got->summary.cot, 0.0804946865668708);
  EXPECT_EQ(got->summary.distance_m, 4.0);
  EXPECT_EQ(got->summary.time_s, 7.5885);
  EXPECT_EQ(got->summary.energy_j, 20.8373);
  EXPECT_EQ(got->summary.mean_power_w, 2.7459);
  EXPECT_EQ(got->summary.mean_speed_m_s, 0.52711);
  EXPECT_EQ(got->summary.energy_balance_residual, 3.37e-08);
  EXPECT_EQ(got->sample_rows, 0);
  EXPECT_FALSE(store->get_samples(made.id));
  EXPECT_FALSE(store->get_run("01NOSUCHRUN0000000000000000"));
}

TEST_F(SqliteStoreTest, RovSummaryAndIdsAreTimeOrdered) {
  std::vector<std::string> ids;
  for (int i = 0; i < 50; ++i) ids.push_back(store->create_run(new_run(rov_request(1000 + i))).id);
  for (std::size_t i = 1; i < ids.size(); ++i) EXPECT_LT(ids[i - 1], ids[i]);
  const auto r = store->get_run(ids[7]);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->robot, "rov");
  EXPECT_EQ(r->summary.tau_x_n, 1007);
  EXPECT_FALSE(r->summary.links);
  EXPECT_FALSE(r->summary.pattern);
}

TEST_F(SqliteStoreTest, SamplesRoundTripBitExact) {
  const auto run = store->create_run(new_run(snake_request()));
  SampleTable t;
  t.columns = {"t_s",     "x_m",       "y_m",     "z_m",      "roll_rad",  "pitch_rad",
               "yaw_rad", "speed_m_s", "power_w", "energy_j", "distance_m"};
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 2000 * 11; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    t.values.push_back(std::bit_cast<double>((x & 0x800FFFFFFFFFFFFFull) | (0x3F0ull << 52)));  // varied doubles
  }
  const double specials[] = {-0.0,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::bit_cast<double>(0x7FF8000000ABCDEFull)};  // a NaN with a payload
  for (std::size_t i = 0; i < std::size(specials); ++i) t.values[i * 13] = specials[i];
  FinishRun fin;
  fin.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  fin.samples = t;
  store->finish_run(run.id, fin).get();

  const auto back = store->get_samples(run.id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->columns, t.columns);
  ASSERT_EQ(back->values.size(), t.values.size());
  EXPECT_EQ(std::memcmp(back->values.data(), t.values.data(), t.values.size() * sizeof(double)), 0);
  EXPECT_EQ(back->rows(), 2000u);
  EXPECT_EQ(store->get_run(run.id)->sample_rows, 2000);
}

TEST_F(SqliteStoreTest, IdempotencyKeyConflictReturnsTheExistingRun) {
  NewRun in = new_run(snake_request());
  in.idempotency_key = "client-42";
  const auto first = store->create_run(in);
  try {
    store->create_run(in);
    FAIL() << "the second create with the same key succeeded";
  } catch (const IdempotencyConflict& e) {
    EXPECT_EQ(e.existing().id, first.id);
    EXPECT_EQ(e.existing().idempotency_key, "client-42");
    EXPECT_EQ(e.existing().request_hash, first.request_hash);
  }
  in.idempotency_key = "client-43";
  EXPECT_NE(store->create_run(in).id, first.id);
  in.idempotency_key.reset();  // no key: never a conflict
  store->create_run(in);
  store->create_run(in);
  EXPECT_EQ(store->list_runs({}).total, 4);
}

TEST_F(SqliteStoreTest, TagFilterAndPatch) {
  const auto a = store->create_run(new_run(snake_request(), {"paper", "fig3"}));
  const auto b = store->create_run(new_run(snake_request(), {"paper2"}));
  store->create_run(new_run(snake_request(), {}));
  RunQuery q;
  q.tag = "paper";
  auto page = store->list_runs(q);
  ASSERT_EQ(page.total, 1);  // exact match: "paper2" does not count
  EXPECT_EQ(page.items[0].id, a.id);

  RunPatch p;
  p.tags = std::vector<std::string>{"paper", "final", "paper"};  // duplicates dropped
  p.note = "the good one";
  const auto patched = store->patch_run(b.id, p);
  EXPECT_EQ(patched.tags, (std::vector<std::string>{"paper", "final"}));
  EXPECT_EQ(patched.note, "the good one");
  EXPECT_EQ(store->list_runs(q).total, 2);
  q.tag = "paper2";
  EXPECT_EQ(store->list_runs(q).total, 0);
  q.tag.reset();
  q.text = "GOOD";
  page = store->list_runs(q);
  ASSERT_EQ(page.total, 1);
  EXPECT_EQ(page.items[0].id, b.id);
  q.text = "fin";  // substring of a tag
  EXPECT_EQ(store->list_runs(q).total, 1);
  q.text = "fi";  // two characters: not the trigram index, the same answer ("fig3", "final")
  EXPECT_EQ(store->list_runs(q).total, 2);
  q.text = "e\nf";  // a newline could span note and tags: refused
  EXPECT_THROW(store->list_runs(q), QueryError);
  q.text = "the \"good";  // a double quote inside the phrase
  EXPECT_EQ(store->list_runs(q).total, 0);
  q.text = "the good";
  EXPECT_EQ(store->list_runs(q).total, 1);

  RunPatch note_only;
  note_only.note = "";
  EXPECT_EQ(store->patch_run(b.id, note_only).tags, (std::vector<std::string>{"paper", "final"}));
  EXPECT_THROW(store->patch_run("nope", p), NotFoundError);
}

TEST_F(SqliteStoreTest, DeleteCascadesToDocumentsTagsAndSamples) {
  const auto run = store->create_run(new_run(snake_request(), {"x", "y"}));
  const auto keep = store->create_run(new_run(snake_request(), {"x"}));
  FinishRun fin;
  fin.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  fin.samples = SampleTable{{"t_s", "x_m"}, {0, 0, 1, 0.5}};
  store->finish_run(run.id, fin).get();
  store->finish_run(keep.id, fin).get();
  EXPECT_TRUE(store->delete_run(run.id));
  EXPECT_FALSE(store->delete_run(run.id));
  EXPECT_FALSE(store->get_run(run.id));
  EXPECT_FALSE(store->get_samples(run.id));
  store->flush();
  for (const char* table : {"run_documents", "run_tags", "samples"}) {
    EXPECT_EQ(raw_count(std::string("SELECT count(*) FROM ") + table + " WHERE run_id = '" + run.id + "'"), 0) << table;
    EXPECT_GE(raw_count(std::string("SELECT count(*) FROM ") + table + " WHERE run_id = '" + keep.id + "'"), 1)
        << table;
  }
  EXPECT_TRUE(store->get_samples(keep.id));
}

TEST_F(SqliteStoreTest, StateRules) {
  const auto run = store->create_run(new_run(snake_request()));
  FinishRun fin;
  fin.status = RunState::diverged;
  fin.message = "solver failed";
  store->finish_run(run.id, fin).get();  // queued -> diverged (no result document)
  const auto got = store->get_run(run.id);
  EXPECT_EQ(got->status, RunState::diverged);
  EXPECT_EQ(got->message, "solver failed");
  EXPECT_FALSE(got->result_json);
  EXPECT_THROW(store->finish_run(run.id, fin).get(), ConflictError);
  EXPECT_THROW(store->mark_running(run.id).get(), ConflictError);
  EXPECT_THROW(store->mark_running("missing").get(), NotFoundError);
  EXPECT_THROW(store->finish_run("missing", fin).get(), NotFoundError);
  fin.status = RunState::running;
  EXPECT_THROW(store->finish_run(run.id, fin), ValidationError);
}

TEST_F(SqliteStoreTest, ValidationErrorsNameTheField) {
  auto field_of = [&](NewRun in) -> std::string {
    try {
      store->create_run(std::move(in));
    } catch (const ValidationError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  NewRun bad_tag = new_run(snake_request(), {"ok", std::string(65, 'a')});
  EXPECT_EQ(field_of(bad_tag), "tags[1]");
  EXPECT_EQ(field_of(new_run(snake_request(), {"ok", "tab\there"})), "tags[1]");
  NewRun bad_json = new_run(snake_request());
  bad_json.normalized_request_json = "{not json";
  EXPECT_EQ(field_of(bad_json), "normalized_request");
  NewRun no_robot = new_run(json{{"robot", ""}});  // any name of 1 to 64 bytes is stored (issue 12)
  EXPECT_EQ(field_of(no_robot), "normalized_request.robot");
  NewRun bad_utf8 = new_run(snake_request(), {}, std::string("caf\xC3", 4));
  EXPECT_EQ(field_of(bad_utf8), "note");
  NewRun no_sweep = new_run(snake_request());
  no_sweep.sweep_id = "nope";
  EXPECT_THROW(store->create_run(no_sweep), NotFoundError);

  const auto run = store->create_run(new_run(snake_request()));
  FinishRun fin;
  fin.result_json = "[1, 2";
  EXPECT_THROW(store->finish_run(run.id, fin), ValidationError);
  fin.result_json.clear();
  fin.samples = SampleTable{{"a", "b", "c"}, {1, 2, 3, 4}};
  try {
    store->finish_run(run.id, fin);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "samples.values");
  }
  EXPECT_EQ(store->list_runs({}).total, 1);
}

TEST_F(SqliteStoreTest, AFailedWriteLeavesTheRestOfItsBatch) {
  // Hold the write lock from another connection so that every write below queues up and they
  // share a few transactions; the bad ones must fail alone.
  sql::Connection blocker(path, SQLITE_OPEN_READWRITE);
  blocker.exec("BEGIN IMMEDIATE");
  std::vector<std::future<RunRecord>> futures;
  int expected_missing = 0;
  for (int i = 0; i < 400; ++i) {
    NewRun in = new_run(snake_request(2 + i % 20));
    if (i % 7 == 3) {
      in.sweep_id = "missing-sweep";
      ++expected_missing;
    }
    futures.push_back(store->submit_run(std::move(in)));
  }
  blocker.exec("COMMIT");
  int ok = 0, missing = 0;
  for (auto& f : futures) {
    try {
      f.get();
      ++ok;
    } catch (const NotFoundError& e) {
      EXPECT_EQ(e.kind(), "sweep");
      ++missing;
    }
  }
  EXPECT_EQ(missing, expected_missing);
  EXPECT_EQ(ok, 400 - expected_missing);
  EXPECT_EQ(store->list_runs({}).total, ok);
  const auto stats = store->writer_stats();
  EXPECT_EQ(stats.writes, 400u);
  EXPECT_EQ(stats.failed_writes, static_cast<std::uint64_t>(expected_missing));
  EXPECT_LE(stats.batches, 3u);  // one waiting for the lock, then batches of <= 256
}

TEST_F(SqliteStoreTest, MarkUnfinishedAsCancelledAfterRestart) {
  const auto queued = store->create_run(new_run(snake_request()));
  const auto running = store->create_run(new_run(snake_request()));
  const auto done = store->create_run(new_run(snake_request()));
  store->mark_running(running.id).get();
  FinishRun fin;
  fin.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  store->finish_run(done.id, fin).get();
  NewSweep sw;
  sw.spec_json = R"({"base":{},"vary":{}})";
  sw.total = 3;
  sw.status = SweepState::running;
  const auto sweep = store->create_sweep(sw);

  reopen();
  const auto n = store->mark_unfinished_as_cancelled(parse_utc("2024-06-01T00:00:00Z").value());
  EXPECT_EQ(n.runs, 2);
  EXPECT_EQ(n.sweeps, 1);
  for (const auto& id : {queued.id, running.id}) {
    const auto r = store->get_run(id);
    EXPECT_EQ(r->status, RunState::cancelled);
    EXPECT_EQ(r->finished_at, "2024-06-01T00:00:00.000Z");
    EXPECT_NE(r->message.find("cancelled"), std::string::npos);
  }
  EXPECT_EQ(store->get_run(done.id)->status, RunState::completed);
  EXPECT_EQ(store->get_sweep(sweep.id)->status, SweepState::cancelled);
  EXPECT_EQ(store->mark_unfinished_as_cancelled().runs, 0);
}

TEST_F(SqliteStoreTest, CommittedWritesSurviveAProcessCrash) {
  store.reset();
  int pipefd[2];
  ASSERT_EQ(pipe(pipefd), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: durable writes, then a crash (no destructor, no checkpoint, WAL left behind).
    close(pipefd[0]);
    std::string ids;
    try {
      StoreOptions o;  // synchronous = FULL, the default
      auto s = SqliteStore::open(path, o);
      const auto a = s.create_run(new_run(snake_request()));
      s.mark_running(a.id).get();
      const auto b = s.create_run(new_run(snake_request()));
      FinishRun fin;
      fin.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
      s.finish_run(b.id, fin).get();  // resolved: "reported completed"
      ids = a.id + " " + b.id;
      if (write(pipefd[1], ids.data(), ids.size()) != static_cast<ssize_t>(ids.size())) _exit(3);
      _exit(0);
    } catch (...) {
      _exit(2);
    }
  }
  close(pipefd[1]);
  char buf[128] = {};
  const auto n = read(pipefd[0], buf, sizeof buf - 1);
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  ASSERT_GT(n, 0);
  const std::string ids(buf, static_cast<std::size_t>(n));
  const std::string running_id = ids.substr(0, ids.find(' ')), done_id = ids.substr(ids.find(' ') + 1);

  reopen(StoreOptions{});
  EXPECT_EQ(store->get_run(done_id)->status, RunState::completed);
  EXPECT_TRUE(store->get_run(done_id)->result_json);
  EXPECT_EQ(store->get_run(running_id)->status, RunState::running);
  EXPECT_EQ(store->mark_unfinished_as_cancelled().runs, 1);
  EXPECT_EQ(store->get_run(running_id)->status, RunState::cancelled);
}

TEST_F(SqliteStoreTest, ProgressIsInMemoryAndDroppedOnFinish) {
  const auto run = store->create_run(new_run(snake_request()));
  store->update_progress(run.id, RunProgress{1.5, 0.4, 3.0, 0.1});
  EXPECT_FALSE(store->get_run(run.id)->progress);  // queued: no progress shown
  store->mark_running(run.id).get();
  const auto r = store->get_run(run.id);
  ASSERT_TRUE(r->progress);
  EXPECT_EQ(r->progress->distance_m, 0.4);
  store->finish_run(run.id, FinishRun{}).get();
  EXPECT_FALSE(store->get_run(run.id)->progress);
}

TEST_F(SqliteStoreTest, FlushMakesQueuedWritesVisible) {
  std::vector<std::string> ids;
  for (int i = 0; i < 100; ++i) ids.push_back(store->create_run(new_run(snake_request())).id);
  for (const auto& id : ids) (void)store->mark_running(id);  // not waited for
  store->flush();
  RunQuery q;
  q.status = "running";
  EXPECT_EQ(store->list_runs(q).total, 100);
  EXPECT_EQ(store->writer_stats().queued, 0u);
}

TEST_F(SqliteStoreTest, Sweeps) {
  NewSweep in;
  in.spec_json = R"({"base":{"robot":"snake"},"vary":{"gait.alpha_deg":[10,20,30]}})";
  in.total = 3;
  const auto sw = store->create_sweep(in);
  EXPECT_EQ(sw.status, SweepState::queued);
  NewRun run = new_run(snake_request());
  run.sweep_id = sw.id;
  const auto r1 = store->create_run(run);
  store->create_run(run);
  store->create_run(new_run(snake_request()));

  SweepUpdate u;
  u.status = SweepState::running;
  u.done_add = 1;
  store->update_sweep(sw.id, u).get();
  SweepUpdate v;
  v.done_add = 1;
  v.failed_add = 1;
  store->update_sweep(sw.id, v).get();
  auto got = store->get_sweep(sw.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, SweepState::running);
  EXPECT_EQ(got->done, 2);
  EXPECT_EQ(got->failed, 1);
  EXPECT_EQ(got->total, 3);
  EXPECT_EQ(got->spec_json, in.spec_json);
  SweepUpdate set;
  set.done = 0;
  set.status = SweepState::completed;
  store->update_sweep(sw.id, set).get();
  EXPECT_EQ(store->get_sweep(sw.id)->done, 0);
  EXPECT_EQ(store->get_sweep(sw.id)->status, SweepState::completed);
  EXPECT_THROW(store->update_sweep("nope", v).get(), NotFoundError);
  EXPECT_FALSE(store->get_sweep("nope"));

  RunQuery q;
  q.sweep_id = sw.id;
  EXPECT_EQ(store->list_runs(q).total, 2);
  EXPECT_EQ(store->get_run(r1.id)->sweep_id, sw.id);
  EXPECT_EQ(store->list_sweeps().size(), 1u);
  EXPECT_EQ(store->list_sweeps().front().id, sw.id);
}

TEST_F(SqliteStoreTest, SweepReportIsStoredReplacedAndSurvivesReopen) {
  NewSweep in;
  in.spec_json = R"({"study":"paper","quick":true})";
  in.total = 1;
  const auto sw = store->create_sweep(in);
  EXPECT_FALSE(store->get_sweep_report(sw.id));  // none until one is put
  store->put_sweep_report(sw.id, R"({"claims":[1]})").get();
  store->put_sweep_report(sw.id, R"({"claims":[1,2]})").get();  // replaces
  EXPECT_EQ(json::parse(*store->get_sweep_report(sw.id)), json::parse(R"({"claims":[1,2]})"));
  EXPECT_THROW(store->put_sweep_report(sw.id, "{not json"), ValidationError);
  EXPECT_THROW(store->put_sweep_report("nope", "{}").get(), NotFoundError);
  EXPECT_EQ(raw_count("SELECT count(*) FROM sweep_reports"), 1);
  // The message: empty until set, kept by updates that do not set it.
  EXPECT_EQ(store->get_sweep(sw.id)->message, "");
  SweepUpdate why;
  why.status = SweepState::failed;
  why.message = "the disk is full";
  store->update_sweep(sw.id, why).get();
  SweepUpdate count;
  count.done_add = 1;
  store->update_sweep(sw.id, count).get();
  EXPECT_EQ(store->get_sweep(sw.id)->message, "the disk is full");
  // A sweep left running by a crash is cancelled at the next start, saying so.
  NewSweep running;
  running.spec_json = "{}";
  running.status = SweepState::running;
  const auto left = store->create_sweep(running);
  EXPECT_EQ(store->mark_unfinished_as_cancelled().sweeps, 1);
  EXPECT_EQ(store->get_sweep(left.id)->status, SweepState::cancelled);
  EXPECT_NE(store->get_sweep(left.id)->message.find("server stopped"), std::string::npos);
  reopen();
  EXPECT_EQ(json::parse(*store->get_sweep_report(sw.id)), json::parse(R"({"claims":[1,2]})"));
}

TEST_F(SqliteStoreTest, QueryErrorsCarryFieldValueAndLimit) {
  store->create_run(new_run(snake_request()));
  auto error_of = [&](RunQuery q) -> std::optional<QueryError> {
    try {
      store->list_runs(q);
    } catch (const QueryError& e) {
      return e;
    }
    return std::nullopt;
  };
  RunQuery q;
  q.sort = "-energy; DROP TABLE runs";
  auto e = error_of(q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "sort");
  EXPECT_EQ(e->value(), "-energy; DROP TABLE runs");
  EXPECT_NE(e->limit().find("cot"), std::string::npos);

  q = {};
  q.limit = 501;
  e = error_of(q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "limit");
  EXPECT_EQ(e->value(), "501");
  EXPECT_NE(e->limit().find("500"), std::string::npos);
  q.limit = 0;
  EXPECT_TRUE(error_of(q));

  q = {};
  q.cursor = "!!not-base64!!";
  EXPECT_EQ(error_of(q).value().field(), "cursor");
  q.cursor = "eyJhIjoxfQ";  // {"a":1}: base64url, but no cursor
  EXPECT_EQ(error_of(q).value().field(), "cursor");

  // A cursor of another sort is refused.
  for (int i = 0; i < 3; ++i) store->create_run(new_run(snake_request()));
  RunQuery by_cot;
  by_cot.sort = "cot";
  by_cot.limit = 1;
  const auto page = store->list_runs(by_cot);
  ASSERT_TRUE(page.next_cursor);
  q = {};
  q.cursor = page.next_cursor;
  e = error_of(q);
  ASSERT_TRUE(e);
  EXPECT_NE(e->limit().find("sort=cot"), std::string::npos) << e->limit();

  q = {};
  q.ranges = {RangeFilter{"note", 1.0, std::nullopt}};
  EXPECT_EQ(error_of(q).value().field(), "range");
  q.ranges = {RangeFilter{"cot", 2.0, 1.0}};
  EXPECT_EQ(error_of(q).value().field(), "cot_min");
  q = {};
  q.created_after = "yesterday";
  EXPECT_EQ(error_of(q).value().field(), "created_after");
  q = {};
  q.status = "done";
  EXPECT_EQ(error_of(q).value().field(), "status");
  q = {};
  q.robot = std::string(65, 'r');  // longer than any robot name the store keeps
  EXPECT_EQ(error_of(q).value().field(), "robot");
  EXPECT_THROW(store->list_sweeps(0), QueryError);
  EXPECT_EQ(store->list_runs({}).total, 4);  // and nothing was dropped
}

TEST_F(SqliteStoreTest, ParseRunQueryFromUrlParameters) {
  const auto q = parse_run_query({{"robot", "snake"},
                                  {"status", "completed"},
                                  {"links", "10"},
                                  {"cot_max", "0.5"},
                                  {"cot_min", "0.01"},
                                  {"mean_speed_m_s_min", "0.2"},
                                  {"tag", "paper"},
                                  {"q", "eel"},
                                  {"sort", "-cot"},
                                  {"limit", "20"},
                                  {"created_after", "2024-01-01"}});
  EXPECT_EQ(q.robot, "snake");
  EXPECT_EQ(q.links, 10);
  EXPECT_EQ(q.sort, "-cot");
  EXPECT_EQ(q.limit, 20u);
  EXPECT_EQ(q.text, "eel");
  ASSERT_EQ(q.ranges.size(), 2u);  // cot (min and max), mean_speed_m_s
  EXPECT_NO_THROW(store->list_runs(q));
  auto field_of = [](std::vector<std::pair<std::string, std::string>> p) -> std::string {
    try {
      parse_run_query(p);
    } catch (const QueryError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of({{"colour", "red"}}), "colour");
  EXPECT_EQ(field_of({{"note_max", "1"}}), "note_max");
  EXPECT_EQ(field_of({{"limit", "501"}}), "limit");
  EXPECT_EQ(field_of({{"limit", "ten"}}), "limit");
  EXPECT_EQ(field_of({{"cot_max", "nan"}}), "cot_max");
  EXPECT_EQ(field_of({{"cot_max", "0.1x"}}), "cot_max");
  EXPECT_EQ(field_of({{"sort", "cot"}, {"sort", "-cot"}}), "sort");
  EXPECT_EQ(field_of({{"sort", "message"}}), "sort");
  EXPECT_EQ(field_of({{"cot_min", "3"}, {"cot_max", "1"}}), "cot_min");
}

TEST_F(SqliteStoreTest, ConcurrentReadersWhileTheWriterWrites) {
  constexpr int kRuns = 400;
  std::atomic<bool> writing{true};
  std::atomic<int> reads{0};
  std::thread writer([&] {
    for (int i = 0; i < kRuns; ++i) {
      const auto r = store->create_run(new_run(snake_request(2 + i % 10), {"c"}));
      FinishRun fin;
      fin.result_json = result_doc(4, 1 + i, 10 + i, 0.01 * (i % 50), 2, 0.5, 1e-9).dump();
      (void)store->finish_run(r.id, fin);
    }
    store->flush();
    writing = false;
  });
  std::vector<std::thread> readers;
  std::vector<std::string> failures(3);
  for (int t = 0; t < 3; ++t) {
    readers.emplace_back([&, t] {
      std::int64_t last_total = 0;
      for (int iter = 0; iter < 2000 && (writing || iter == 0); ++iter) {
        RunQuery q;
        q.sort = t == 0 ? "-created_at" : (t == 1 ? "cot" : "-energy_j");
        q.limit = 25;
        q.tag = "c";
        const auto page = store->list_runs(q);
        if (page.total < last_total) failures[t] = "total went down";
        last_total = page.total;
        for (const auto& item : page.items) {
          if (item.status == RunState::completed && !item.summary.cot) failures[t] = "completed run without cot";
        }
        if (!page.items.empty()) {
          const auto one = store->get_run(page.items.front().id);
          if (!one || one->normalized_request_json.empty()) failures[t] = "listed run not readable";
        }
        ++reads;
      }
    });
  }
  writer.join();
  for (auto& r : readers) r.join();
  for (const auto& f : failures) EXPECT_EQ(f, "");
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(store->list_runs(RunQuery{}).total, kRuns);
}

TEST_F(SqliteStoreTest, FullDurabilityWorksToo) {
  reopen(StoreOptions{});
  const auto r = store->create_run(new_run(snake_request()));
  FinishRun fin;
  fin.result_json = result_doc(4, 7, 20, std::nullopt, 2.7, 0.5, 1e-8).dump();  // cot absent: d <= 0
  store->finish_run(r.id, fin).get();
  EXPECT_FALSE(store->get_run(r.id)->summary.cot);
  EXPECT_EQ(store->get_run(r.id)->summary.energy_j, 20);
}

TEST_F(SqliteStoreTest, IntegrityCheckReportsProblems) {
  const auto run = store->create_run(new_run(snake_request(), {"a"}, "some note"));
  std::vector<std::string> problems;
  EXPECT_TRUE(store->integrity_check(&problems));
  {
    sql::Connection raw(path, SQLITE_OPEN_READWRITE);  // foreign_keys is off on this connection
    raw.exec("INSERT INTO run_tags (tag, run_id) VALUES ('orphan', 'no-such-run')");
  }
  EXPECT_FALSE(store->integrity_check(&problems));
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("foreign key"), std::string::npos) << problems[0];
  {
    sql::Connection raw(path, SQLITE_OPEN_READWRITE);
    raw.exec("DELETE FROM run_tags WHERE run_id = 'no-such-run'");
    raw.exec("UPDATE run_text_content SET c0 = 'tampered' WHERE id = (SELECT seq FROM runs LIMIT 1)");
  }
  EXPECT_FALSE(store->integrity_check(&problems));
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("run_text"), std::string::npos) << problems[0];
  {
    sql::Connection raw(path, SQLITE_OPEN_READWRITE);
    raw.exec("INSERT INTO run_text (run_text) VALUES ('rebuild')");
  }
  EXPECT_TRUE(store->integrity_check(&problems)) << problems.front();
  (void)run;
}

// list_version() (db/store.hpp): stable while nothing is written, moved by every kind of
// committed write, by this store's writer and by another connection to the file (as another
// process would write it: a plain SQLite connection here).
TEST_F(SqliteStoreTest, ListVersionMovesOnEveryCommit) {
  auto version = [&] {
    const auto v = store->list_version();
    EXPECT_TRUE(v);
    return v.value_or(0);
  };
  std::uint64_t v = version();
  EXPECT_EQ(version(), v) << "nothing was written";
  auto expect_moved = [&](const char* what) {
    const std::uint64_t now = version();
    EXPECT_GT(now, v) << what;
    EXPECT_EQ(version(), now) << "nothing was written after " << what;
    v = now;
  };
  const auto run = store->create_run(new_run(snake_request()));
  expect_moved("create_run");
  store->mark_running(run.id).get();
  expect_moved("mark_running");
  FinishRun fin;
  fin.result_json = result_doc(4, 7, 20, 0.08, 2.7, 0.5, 1e-8).dump();
  store->finish_run(run.id, fin).get();
  expect_moved("finish_run");
  RunPatch p;
  p.tags = std::vector<std::string>{"new"};
  store->patch_run(run.id, p);
  expect_moved("patch_run");
  {
    sql::Connection other(path, SQLITE_OPEN_READWRITE);
    other.exec("UPDATE runs SET note = 'written by hand'");
  }
  expect_moved("another connection's UPDATE");
  EXPECT_TRUE(store->delete_run(run.id));
  expect_moved("delete_run");
}

// The order list_version() promises: a page read after the version was taken may be kept under
// it, and such a kept page is never older than a write committed before a later request began.
// Writers commit runs while readers take the version, then read the page (or take the one kept
// under that version): each page must count every run committed before the request started.
// With the version taken after the read, or a reader that did not move the generation when its
// connection saw a commit, stale pages are served and this fails.
TEST_F(SqliteStoreTest, PagesKeptUnderListVersionAreNeverStale) {
  std::atomic<std::int64_t> committed{0};
  std::atomic<bool> done{false};
  std::mutex kept_mutex;
  std::map<std::uint64_t, std::int64_t> kept;  // version -> the page's total
  std::atomic<int> stale{0}, hits{0};
  std::thread writer([&] {
    for (int i = 0; i < 150; ++i) {
      store->create_run(new_run(snake_request()));
      committed.fetch_add(1);
    }
    done = true;
  });
  auto reader = [&] {
    RunQuery q;
    q.limit = 5;
    while (!done) {
      const std::int64_t before = committed.load();
      const std::uint64_t v = store->list_version().value();
      std::int64_t total = -1;
      {
        std::lock_guard lock(kept_mutex);
        if (auto it = kept.find(v); it != kept.end()) {
          total = it->second;
          hits.fetch_add(1);
        }
      }
      if (total < 0) {
        total = store->list_runs(q).total;
        std::lock_guard lock(kept_mutex);
        kept.emplace(v, total);
      }
      if (total < before) stale.fetch_add(1);
    }
  };
  std::thread r1(reader), r2(reader), r3(reader);
  writer.join();
  r1.join();
  r2.join();
  r3.join();
  EXPECT_EQ(stale.load(), 0);
  EXPECT_GT(hits.load(), 0) << "the versions never repeated: nothing was ever served from the kept pages";
}

TEST(Summary, DocumentsOfOtherVersionsStillSummarize) {
  RunSummary s;
  summarize_request(json{{"robot", "snake"}, {"gait", "not an object"}}, s);
  EXPECT_FALSE(s.pattern);
  summarize_result(json{{"cot", "n/a"}, {"time_s", 3}}, s);
  EXPECT_FALSE(s.cot);
  EXPECT_EQ(s.time_s, 3.0);
  EXPECT_THROW(robot_of_request(json::object()), ValidationError);
}

TEST(Timestamps, FormatAndParse) {
  const auto t = parse_utc("2024-02-29T23:59:59.999Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(format_utc(*t), "2024-02-29T23:59:59.999Z");
  EXPECT_EQ(format_utc(*parse_utc("2024-03-01T01:30:00+02:00")), "2024-02-29T23:30:00.000Z");
  EXPECT_EQ(format_utc(*parse_utc("2024-03-01")), "2024-03-01T00:00:00.000Z");
  EXPECT_EQ(format_utc(*parse_utc("2024-03-01T00:00:00.1234567Z")), "2024-03-01T00:00:00.123Z");
  for (const char* bad : {"2024-02-30", "2024-13-01", "2024-03-01T00:00:00", "2024-03-01T25:00Z", "yesterday", ""})
    EXPECT_FALSE(parse_utc(bad)) << bad;
}

}  // namespace
}  // namespace eelab::db::test
