cmake_minimum_required(VERSION 3.25)
project(eelab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EELAB_BUILD_TESTS "Build the unit tests" ON)
option(EELAB_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
# HTTPS/WSS of `eelab serve --tls-cert` (Debian's libssl-dev; shared, as libpq links it too, in the
# PostgreSQL module).
find_package(OpenSSL 1.1.1 REQUIRED)
include(cmake/static_deps.cmake)  # eelab::sundials, eelab::yaml_cpp, eelab::sqlite3, eelab::pagmo

# Version: release from project(), commit from git at configure time ("unknown" outside a checkout).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE EELAB_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EELAB_GIT_COMMIT)
  set(EELAB_GIT_COMMIT "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/eelab/version.hpp @ONLY)

add_compile_options(-Wall -Wextra -Wpedantic)

# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only; every library is then built with
# coverage instrumentation and ASan+UBSan, so use a separate build dir (build-fuzz).
option(EELAB_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(EELAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EELAB_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# models/: pure numerics, Eigen only.
add_library(eelab_models
  models/gait.cpp
  models/snake_model.cpp
  models/snake_newton_euler.cpp
  models/snake_articulated.cpp
  models/rov_model.cpp)
target_include_directories(eelab_models PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(eelab_models PUBLIC Eigen3::Eigen)

# sim/: integrators (SUNDIALS CVODES, Boost.Odeint), robot systems, the run driver.
add_library(eelab_sim
  sim/integrator.cpp
  sim/cvodes_integrator.cpp
  sim/odeint_integrator.cpp
  sim/radau_integrator.cpp
  sim/snake_system.cpp
  sim/rov_system.cpp
  sim/robot_registry.cpp
  sim/run_spec.cpp
  sim/run_result.cpp
  sim/mission.cpp
  sim/dense_maxima.cpp
  sim/run_driver.cpp
  sim/simulate.cpp)
target_link_libraries(eelab_sim PUBLIC eelab_models Boost::headers eelab::sundials)

# api/: JSON <-> plain structs, validation, problem documents, the OpenAPI contract.
# api/openapi.yaml is embedded in the binary (regenerated when the YAML changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/api/openapi.yaml)
file(READ ${CMAKE_SOURCE_DIR}/api/openapi.yaml EELAB_OPENAPI_YAML)
configure_file(cmake/openapi_yaml.cpp.in ${CMAKE_BINARY_DIR}/generated/openapi_yaml.cpp @ONLY)
add_library(eelab_api
  api/problem.cpp
  api/json_text.cpp
  api/input_file.cpp
  api/json_writer.cpp
  api/csv.cpp
  api/field_reader.cpp
  api/run_request_json.cpp
  api/run_result_json.cpp
  api/version.cpp
  api/presets.cpp
  api/robot_registry.cpp
  api/snake_robot.cpp
  api/rov_robot.cpp
  api/field_path.cpp
  api/openapi_document.cpp
  ${CMAKE_BINARY_DIR}/generated/openapi_yaml.cpp)
target_include_directories(eelab_api PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(eelab_api PUBLIC eelab_sim nlohmann_json::nlohmann_json PRIVATE eelab::yaml_cpp)

# server/: Boost.Beast HTTP server, router, worker pool, REST handlers.
add_library(eelab_server
  server/http_message.cpp
  server/router.cpp
  server/static_files.cpp
  server/server_config.cpp
  server/tls_context.cpp
  server/auth.cpp
  server/origin_check.cpp
  server/http_session.cpp
  server/http_server.cpp
  server/run_manager.cpp
  server/meta_handlers.cpp
  server/metrics.cpp
  server/run_export.cpp
  server/list_page_cache.cpp
  server/run_service.cpp
  server/run_summary.cpp
  server/live_session.cpp
  server/ws_session.cpp
  server/stream_frame.cpp
  server/stream_message.cpp
  server/stream_service.cpp
  server/run_watch.cpp
  server/sweep_results.cpp
  server/sweep_scheduler.cpp
  server/sweep_service.cpp
  server/optimization_service.cpp)
target_link_libraries(eelab_server PUBLIC eelab_api eelab_db eelab_run_recorder eelab_sweep eelab_optimize
                      Boost::headers Threads::Threads OpenSSL::SSL OpenSSL::Crypto)

# db/: the result store (db/store.hpp) with its SQLite backend (sqlite3.h stays private to db/).
# eelab_db_common: what both backends share (position-independent: it is linked into eelab and
# into the PostgreSQL module below as well).
add_library(eelab_db_common STATIC
  db/errors.cpp
  db/records.cpp
  db/summary.cpp
  db/store_events.cpp
  db/store_url.cpp
  db/run_query.cpp
  db/internal/codec.cpp
  db/internal/query_plan.cpp
  db/internal/validation.cpp)
set_target_properties(eelab_db_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(eelab_db_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(eelab_db_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
add_library(eelab_db
  db/open_store.cpp
  db/sqlite_store.cpp
  db/sqlite_store_reads.cpp
  db/internal/sqlite.cpp
  db/internal/sqlite_readers.cpp
  db/internal/sqlite_rows.cpp
  db/internal/sqlite_writer.cpp
  db/internal/store_lock.cpp
  db/internal/schema.cpp)
target_link_libraries(eelab_db PUBLIC eelab_db_common PRIVATE eelab::sqlite3)
# The PostgreSQL backend (libpqxx 6.4 from Debian's libpqxx-dev has no CMake config: pkg-config)
# is a module, eelab-postgres.so next to eelab, that eelab_db loads only for a postgresql:// store
# (db/internal/postgres_module.hpp): libpq's twenty-odd shared libraries are then no part of every
# start. It carries its own copy of eelab_db_common and exports one symbol (hidden visibility,
# --exclude-libs), so the executables export nothing. Built with eelab (a dependency).
option(EELAB_POSTGRES "Build the PostgreSQL store backend (libpqxx)" ON)
if(EELAB_POSTGRES)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx libpq)
  set(EELAB_STORE_BUILD "${PROJECT_VERSION}+${EELAB_GIT_COMMIT}")  # module and loader must agree
  add_library(eelab_postgres MODULE db/postgres_module.cpp db/postgres_store.cpp db/postgres_store_sweeps.cpp
    db/postgres_job_queue.cpp db/postgres_store_reads.cpp db/internal/postgres_pool.cpp
    db/internal/postgres_listener.cpp db/internal/postgres_rows.cpp db/internal/postgres_schema.cpp)
  set_target_properties(eelab_postgres PROPERTIES OUTPUT_NAME eelab-postgres PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(eelab_postgres PRIVATE eelab_db_common PkgConfig::PQXX)
  target_compile_definitions(eelab_postgres PRIVATE EELAB_STORE_BUILD="${EELAB_STORE_BUILD}")
  target_link_options(eelab_postgres PRIVATE "LINKER:--exclude-libs,ALL")
  # Every symbol from its own libraries, checked at link time (not with the sanitizers, whose
  # runtimes are linked into the executables only).
  if(NOT EELAB_FUZZ AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_link_options(eelab_postgres PRIVATE "LINKER:--no-undefined")
  endif()
  target_sources(eelab_db PRIVATE db/internal/postgres_loader.cpp)
  set_source_files_properties(db/internal/postgres_loader.cpp PROPERTIES
    COMPILE_DEFINITIONS "EELAB_STORE_BUILD=\"${EELAB_STORE_BUILD}\"")
  target_link_libraries(eelab_db PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(eelab_db PRIVATE EELAB_WITH_POSTGRES=1)
endif()
# server/run_recorder: a finished run as the store's row, shared by the server and `eelab worker`
# (which links no other part of server/).
add_library(eelab_run_recorder server/run_recorder.cpp)
target_link_libraries(eelab_run_recorder PUBLIC eelab_api eelab_db)
add_executable(eelab_db_seed db/tools/seed_runs.cpp)
target_link_libraries(eelab_db_seed PRIVATE eelab_db eelab::sqlite3)

# sweep/: the sweep engine and the paper's studies (eelab sweep, eelab paper).
add_subdirectory(sweep)
# optimize/: `eelab optimize` (NLopt, pagmo2) on the sweep engine.
add_subdirectory(optimize)

# cli/: the eelab program, and the subcommands built as programs of their own beside it
# (cli/sibling_program.hpp): eelab-serve (the server: Boost.Beast, OpenSSL) and eelab-optimize
# (pagmo, NLopt, TBB), so that no other command loads their libraries at its start.
add_library(eelab_cli_common cli/usage.cpp cli/options.cpp)
target_link_libraries(eelab_cli_common PUBLIC eelab_api)
add_executable(eelab cli/main.cpp cli/sibling_program.cpp cli/simulate_command.cpp cli/worker_command.cpp
  cli/sweep_command.cpp cli/cluster_sweep.cpp cli/paper_command.cpp)
target_link_libraries(eelab PRIVATE eelab_cli_common eelab_api eelab_run_recorder eelab_sweep)
add_executable(eelab_serve_program cli/serve_main.cpp cli/serve_command.cpp)
target_link_libraries(eelab_serve_program PRIVATE eelab_cli_common eelab_server)
target_compile_definitions(eelab_serve_program PRIVATE EELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(eelab_optimize_program cli/optimize_main.cpp cli/optimize_command.cpp)
target_link_libraries(eelab_optimize_program PRIVATE eelab_cli_common eelab_optimize)
set_target_properties(eelab_serve_program PROPERTIES OUTPUT_NAME eelab-serve)
set_target_properties(eelab_optimize_program PROPERTIES OUTPUT_NAME eelab-optimize)
# Whatever builds or runs eelab (scripts/build.sh, the tests) gets the programs and the module.
add_dependencies(eelab eelab_serve_program eelab_optimize_program)
if(EELAB_POSTGRES)
  add_dependencies(eelab eelab_postgres)
endif()

if(EELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EELAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(EELAB_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
