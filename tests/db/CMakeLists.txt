# Run store tests (temporary files under /tmp, removed afterwards).
eelab_test(db_test schema_test.cpp sqlite_store_test.cpp list_runs_test.cpp codec_test.cpp fault_test.cpp)
target_link_libraries(db_test PRIVATE eelab_db eelab::sqlite3)

# The store contract through db::open_store and db::Store only, once per backend: SQLite always,
# PostgreSQL when EELAB_TEST_PG_URL names a server (else those cases are skipped, saying so;
# scripts/test-postgres.sh sets it).
# The PostgreSQL half goes through the real module, built beside eelab (EELAB_POSTGRES_MODULE:
# this program does not live next to it).
eelab_test(db_store_contract_test store_contract_test.cpp)
target_link_libraries(db_store_contract_test PRIVATE eelab_db)
if(EELAB_POSTGRES)
  target_compile_definitions(db_store_contract_test PRIVATE EELAB_POSTGRES_MODULE_FILE="$<TARGET_FILE:eelab_postgres>")
  add_dependencies(db_store_contract_test eelab_postgres)
endif()

# Summary extraction against the real request/result documents of api/.
eelab_test(db_contract_test contract_test.cpp)
target_link_libraries(db_contract_test PRIVATE eelab_db eelab_api)

# The 100 000-run benchmark: label "perf", not "unit"; off by default (plain ctest runs
# every test). ctest -L perf after configuring with -DEELAB_DB_PERF_TEST=ON.
option(EELAB_DB_PERF_TEST "Register the db seeding benchmark as a ctest (label perf)" OFF)
if(EELAB_DB_PERF_TEST)
  add_test(NAME db_seed_100k COMMAND eelab_db_seed --runs 100000 --db ${CMAKE_CURRENT_BINARY_DIR}/seed.db)
  set_tests_properties(db_seed_100k PROPERTIES LABELS perf TIMEOUT 1800)
endif()
