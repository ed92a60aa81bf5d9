// Opening files: new, empty, older schema, newer schema, not SQLite, corrupt, foreign.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <type_traits>

#include "db/internal/schema.hpp"
#include "db/internal/sqlite.hpp"
#include "db/summary_columns.hpp"
#include "db_test_util.hpp"

namespace eelab::db::test {
namespace {

std::int64_t pragma_int(const std::string& path, const char* pragma) {
  sql::Connection c(path, SQLITE_OPEN_READWRITE);
  const auto v = sql::query_value(c, pragma);
  return v.index() == 1 ? std::get<std::int64_t>(v) : -1;
}

std::string pragma_text(const std::string& path, const char* pragma) {
  sql::Connection c(path, SQLITE_OPEN_READWRITE);
  const auto v = sql::query_value(c, pragma);
  return v.index() == 3 ? std::get<std::string>(v) : "";
}

std::int64_t count_objects(const std::string& path, const char* type) {
  sql::Connection c(path, SQLITE_OPEN_READWRITE);
  sql::Statement s(c, "SELECT count(*) FROM sqlite_schema WHERE type = ? AND name NOT LIKE 'sqlite_%'");
  sql::Reset r(s);
  s.bind(1, type);
  s.step();
  return s.int64(0);
}

OpenError::Reason open_error(const std::string& path, StoreOptions options = {}) {
  try {
    SqliteStore::open(path, options);
  } catch (const OpenError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.reason();
  }
  ADD_FAILURE() << "opening " << path << " did not fail";
  return OpenError::Reason::io;
}

void expect_open_fails_and_file_untouched(const std::string& path, OpenError::Reason reason, const char* words) {
  const std::string before = read_bytes(path);
  try {
    SqliteStore::open(path);
    ADD_FAILURE() << "opening " << path << " did not fail";
  } catch (const OpenError& e) {
    EXPECT_EQ(e.reason(), reason) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("untouched"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_bytes(path), before) << "the file was modified";
  EXPECT_FALSE(std::filesystem::exists(path + "-wal") && std::filesystem::file_size(path + "-wal") > 0);
}

TEST(Schema, NewFileGetsLatestVersionInWalMode) {
  TempDir dir;
  const auto path = dir.file("runs.db");
  {
    auto store = SqliteStore::open(path);
    EXPECT_EQ(store.schema_version(), SqliteStore::latest_schema_version());
    expect_integrity(store);
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), SqliteStore::latest_schema_version());
  EXPECT_EQ(pragma_int(path, "PRAGMA application_id"), detail::kApplicationId);
  EXPECT_EQ(pragma_text(path, "PRAGMA journal_mode"), "wal");
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    for (const char* table : {"sweeps", "runs", "run_documents", "run_tags", "samples", "run_text"}) {
      sql::Statement s(c, "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?");
      sql::Reset r(s);
      s.bind(1, table);
      s.step();
      EXPECT_EQ(s.int64(0), 1) << table;
    }
  }
  EXPECT_GE(count_objects(path, "index"), 20);
}

// db/summary_columns.hpp is the one list of summary columns the stores' SQL, the filters and the
// summary JSON iterate; the migrations spell the columns out (they are fixed history). So the
// migrated schema must have exactly those columns, each with the SQL type of its member, and
// nothing else besides the record's own columns (a column added to the schema but not to the
// table, or the other way round, fails here).
TEST(Schema, TheSummaryColumnTableIsTheSchemasSummaryColumns) {
  TempDir dir;
  const auto path = dir.file("runs.db");
  { SqliteStore::open(path); }
  std::map<std::string, std::string> declared;  // name -> declared type
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    sql::Statement s(c, "SELECT name, type FROM pragma_table_info('runs')");
    sql::Reset r(s);
    while (s.step()) declared[s.text(0)] = s.text(1);
  }
  const RunSummary types;  // only the members' types are read
  for_each_summary_column(types, [&](const SummaryColumn& col, const auto& value) {
    using V = typename std::decay_t<decltype(value)>::value_type;
    const std::string want = std::is_same_v<V, std::int64_t> ? "INTEGER" : std::is_same_v<V, double> ? "REAL" : "TEXT";
    const auto it = declared.find(std::string(col.name));
    ASSERT_NE(it, declared.end()) << col.name << " is in db/summary_columns.hpp but not in the schema";
    EXPECT_EQ(it->second, want) << col.name;
    declared.erase(it);
  });
  const std::set<std::string> own = {
      "id",           "robot",           "status",   "created_at", "started_at", "finished_at", "version",
      "request_hash", "idempotency_key", "sweep_id", "tags",       "note",       "message",     "seq"};
  std::set<std::string> rest;
  for (const auto& [name, type] : declared) rest.insert(name);
  EXPECT_EQ(rest, own) << "a column of runs that is neither the record's own nor in db/summary_columns.hpp";
}

TEST(Schema, EmptyFileIsMigrated) {
  TempDir dir;
  const auto path = dir.file("empty.db");
  write_bytes(path, "");
  auto store = SqliteStore::open(path);
  EXPECT_EQ(store.schema_version(), SqliteStore::latest_schema_version());
  const auto run = store.create_run(new_run(snake_request()));
  EXPECT_TRUE(store.get_run(run.id).has_value());
  expect_integrity(store);
}

TEST(Schema, EachStepSetsItsUserVersion) {
  TempDir dir;
  const auto path = dir.file("steps.db");
  sql::Connection c(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  ASSERT_GE(detail::migrations().size(), 2u);
  int expected = 1;
  for (const auto& step : detail::migrations()) {
    EXPECT_EQ(step.version, expected++) << "steps must be numbered 1, 2, ... in order";
    detail::migrate(c, step.version);
    const auto v = sql::query_value(c, "PRAGMA user_version");
    EXPECT_EQ(std::get<std::int64_t>(v), step.version);
  }
  detail::migrate(c, detail::latest_schema_version());  // a second run is a no-op
  EXPECT_EQ(std::get<std::int64_t>(sql::query_value(c, "PRAGMA user_version")), detail::latest_schema_version());
}

TEST(Schema, OlderDatabaseIsMigratedForwardKeepingItsRows) {
  TempDir dir;
  const auto path = dir.file("v1.db");
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    detail::migrate(c, 1);
    c.exec(
        "INSERT INTO runs (id, robot, status, created_at, version, request_hash, tags, note, links, cot) "
        "VALUES ('01OLDRUN', 'snake', 'completed', '2024-01-01T00:00:00.000Z', '0.0.9', 'h', '[\"old\"]', "
        "'Legacy note', 7, 0.25);"
        "INSERT INTO run_documents (run_id, request, normalized_request, result) "
        "VALUES ('01OLDRUN', '{}', '{\"robot\":\"snake\"}', '{\"cot\":0.25}');"
        "INSERT INTO run_tags (run_id, tag) VALUES ('01OLDRUN', 'old');");
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), 1);
  EXPECT_EQ(count_objects(path, "index"), 1);  // run_tags_by_run only
  {
    auto store = SqliteStore::open(path);
    EXPECT_EQ(store.schema_version(), SqliteStore::latest_schema_version());
    const auto run = store.get_run("01OLDRUN");
    ASSERT_TRUE(run);
    EXPECT_EQ(run->summary.links, 7);
    EXPECT_EQ(run->result_json, "{\"cot\":0.25}");
    RunQuery q;
    q.tag = "old";
    EXPECT_EQ(store.list_runs(q).total, 1);
    RunQuery text;  // the free-text index was filled from the old rows (migration 3)
    text.text = "legacy";
    EXPECT_EQ(store.list_runs(text).total, 1);
    text.text = "ol";  // short: scanned, same answer (the tag "old")
    EXPECT_EQ(store.list_runs(text).total, 1);
    const auto fresh = store.create_run(new_run(snake_request(), {}, "fresh legacy"));
    text.text = "legacy";
    EXPECT_EQ(store.list_runs(text).total, 2);
    EXPECT_TRUE(store.delete_run("01OLDRUN"));
    EXPECT_EQ(store.list_runs(text).total, 1);
    EXPECT_EQ(store.list_runs(text).items.at(0).id, fresh.id);
    expect_integrity(store);
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), SqliteStore::latest_schema_version());
  EXPECT_GE(count_objects(path, "index"), 20);
}

// Issue 12: a file of schema version 4 (robot limited to snake and rov by a CHECK) opened by
// this eelab: the rows stay, the version is 5, and a robot of another name is stored.
TEST(Schema, Version4FileLosesTheRobotListKeepingItsRows) {
  TempDir dir;
  const auto path = dir.file("v4.db");
  auto runs_sql = [&] {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    const auto v = sql::query_value(c, "SELECT sql FROM sqlite_schema WHERE type = 'table' AND name = 'runs'");
    return v.index() == 3 ? std::get<std::string>(v) : std::string();
  };
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    detail::migrate(c, 4);
    c.exec(
        "INSERT INTO runs (id, robot, status, created_at, version, request_hash, links, cot, seq) VALUES "
        "('01OLDSNAKE', 'snake', 'completed', '2024-01-01T00:00:00.000Z', '0.0.9', 'h', 9, 0.5, 1),"
        "('01OLDROV', 'rov', 'completed', '2024-01-02T00:00:00.000Z', '0.0.9', 'h', NULL, 2.0, 2);"
        "INSERT INTO run_documents (run_id, request, normalized_request, result) VALUES "
        "('01OLDSNAKE', '{}', '{\"robot\":\"snake\"}', '{\"cot\":0.5}'),"
        "('01OLDROV', '{}', '{\"robot\":\"rov\"}', '{\"cot\":2.0}');");
    // The old schema refuses another robot: this is the file the migration starts from.
    EXPECT_THROW(c.exec("INSERT INTO runs (id, robot, status, created_at, version, request_hash, seq) "
                        "VALUES ('01EEL', 'eel', 'queued', '2024-01-03T00:00:00.000Z', 'v', 'h', 3)"),
                 DatabaseError);
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), 4);
  EXPECT_NE(runs_sql().find("CHECK (robot IN ('snake','rov'))"), std::string::npos);
  {
    auto store = SqliteStore::open(path);
    EXPECT_EQ(store.schema_version(), 5);
    ASSERT_TRUE(store.get_run("01OLDSNAKE"));
    EXPECT_EQ(store.get_run("01OLDSNAKE")->summary.links, 9);
    EXPECT_EQ(store.get_run("01OLDROV")->robot, "rov");
    EXPECT_EQ(store.get_run("01OLDROV")->result_json, "{\"cot\":2.0}");
    const auto eel = store.create_run(new_run(nlohmann::json{{"robot", "eel"}}));
    EXPECT_EQ(store.get_run(eel.id)->robot, "eel");
    EXPECT_EQ(store.list_runs({}).total, 3);
    expect_integrity(store);
  }
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), 5);
  const std::string after = runs_sql();
  EXPECT_EQ(after.find("'snake'"), std::string::npos) << after;
  EXPECT_NE(after.find("CHECK (length(robot) BETWEEN 1 AND 64)"), std::string::npos) << after;
  {  // the new CHECK holds in the file itself: an empty name is refused below the store too
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    EXPECT_THROW(c.exec("INSERT INTO runs (id, robot, status, created_at, version, request_hash, seq) "
                        "VALUES ('01EMPTY', '', 'queued', '2024-01-03T00:00:00.000Z', 'v', 'h', 9)"),
                 DatabaseError);
  }
}

TEST(Schema, NewerSchemaIsRefusedWithAClearMessage) {
  TempDir dir;
  const auto path = dir.file("newer.db");
  { SqliteStore::open(path).create_run(new_run(snake_request())); }
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE);
    c.exec(("PRAGMA user_version = " + std::to_string(SqliteStore::latest_schema_version() + 5)).c_str());
  }
  const std::string before = read_bytes(path);
  try {
    SqliteStore::open(path);
    FAIL() << "a newer schema was accepted";
  } catch (const OpenError& e) {
    EXPECT_EQ(e.reason(), OpenError::Reason::schema_too_new);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("newer"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(SqliteStore::latest_schema_version() + 5)), std::string::npos) << msg;
    EXPECT_NE(msg.find("upgrade eelab"), std::string::npos) << msg;
  }
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_EQ(pragma_int(path, "PRAGMA user_version"), SqliteStore::latest_schema_version() + 5);
}

TEST(Schema, NonSqliteFilesAreRefusedAndLeftByteIdentical) {
  TempDir dir;
  const auto text = dir.file("notes.db");
  write_bytes(text, "these are my notes, not a database\n");
  expect_open_fails_and_file_untouched(text, OpenError::Reason::not_a_database, "not an SQLite database");

  const auto big = dir.file("random.db");
  std::string bytes(16384, '\0');
  std::uint32_t x = 12345;
  for (auto& b : bytes) b = static_cast<char>((x = x * 1664525u + 1013904223u) >> 24);
  write_bytes(big, bytes);
  expect_open_fails_and_file_untouched(big, OpenError::Reason::not_a_database, "not an SQLite database");
}

TEST(Schema, CorruptDatabaseIsRefusedAndLeftByteIdentical) {
  TempDir dir;
  const auto path = dir.file("corrupt.db");
  {
    auto store = SqliteStore::open(path, fast_options());
    for (int i = 0; i < 300; ++i) {
      std::string tag = "t";  // (not "t" + to_string(i): GCC 12 warns falsely, -Wrestrict)
      tag += std::to_string(i);
      store.submit_run(new_run(snake_request(3 + i % 10), {tag}));
    }
    store.flush();
  }
  { SqliteStore::open(path); }  // intact, it passes quick_check
  std::string bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), 40u * 4096) << "need a database of several pages";
  // Garbage over the middle of the file: b-tree pages whose headers no longer make sense.
  for (std::size_t i = 0; i < 3 * 4096; ++i) bytes[bytes.size() / 2 + i] = static_cast<char>(0xA5 ^ (i * 7));
  write_bytes(path, bytes);
  expect_open_fails_and_file_untouched(path, OpenError::Reason::corrupt, "corrupt");
}

TEST(Schema, ForeignDatabaseIsRefused) {
  TempDir dir;
  const auto path = dir.file("other.db");
  {
    sql::Connection c(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    c.exec("CREATE TABLE accounts (id INTEGER PRIMARY KEY, name TEXT); INSERT INTO accounts VALUES (1, 'x');");
  }
  expect_open_fails_and_file_untouched(path, OpenError::Reason::foreign_database, "not an eelab run store");

  const auto app = dir.file("app.db");
  {
    sql::Connection c(app, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    c.exec("PRAGMA application_id = 42; CREATE TABLE t (x);");
  }
  expect_open_fails_and_file_untouched(app, OpenError::Reason::foreign_database, "another application");
}

TEST(Schema, MissingFileWithoutCreate) {
  TempDir dir;
  StoreOptions o;
  o.create = false;
  const auto path = dir.file("absent.db");
  EXPECT_EQ(open_error(path, o), OpenError::Reason::not_found);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace eelab::db::test
