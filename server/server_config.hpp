#pragma once
// `eelab serve` settings, from the command line and EELAB_* environment variables
// (the command line wins). parse_server_config throws std::invalid_argument with a message
// naming the option, the value and the limit.

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace eelab::server {

struct ServerConfig {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;
  std::string db_path = "./eelab.db";
  std::string web_root;  // empty: the web/ folder next to the executable's source tree, if any
  int workers = -1;      // simulation threads (-1: hardware concurrency); 0: a front end whose runs
                         // `eelab worker` processes claim from the shared PostgreSQL store
  int io_threads = 2;
  int blocking_threads = 4;     // handlers that may wait (store, sessions, exports): blocking_pool.hpp
  int max_queued = 256;         // queued runs before 503
  int max_sessions = 256;       // paced (realtime_factor) sessions at once before 429
  int max_sweeps = 1;           // sweeps running at once; later ones wait, queued
  int max_pending_sweeps = 32;  // queued + running sweeps before 503
  int max_paced_lifetime_s = 3600, max_paused_s = 600, stall_timeout_s = 10;
  int event_poll_ms = 5000;  // the slow poll behind the store's events (server/run_watch.hpp)
  int list_cache_mb = 32;    // written run-list pages kept (server/list_page_cache.hpp); 0: none
  std::string auth_token_file;
  // Waives the refusals of a non-loopback bind: without a token, and with a token but no TLS
  // (the token then crosses the network in clear text).
  bool insecure = false;
  bool auth_reads = false;  // also require the token for GET
  std::size_t body_limit = 1 << 20;
  int max_connections = 1024;
  std::chrono::seconds header_timeout{10}, body_timeout{30}, idle_timeout{60};
  bool finish_on_stop = false;  // on SIGTERM: finish running runs instead of cancelling them
  std::string auth_token;       // read from auth_token_file
  // HTTPS and WSS on the port (both or neither; server/tls_context.hpp loads them).
  std::string tls_cert_file, tls_key_file;
  bool tls() const { return !tls_cert_file.empty(); }
  // Host header names accepted besides the loopback names and the bound address (a reverse
  // proxy's name); "*" accepts any. Origins (scheme://host[:port]) allowed to make state-changing
  // requests and WebSocket upgrades besides the server's own origin.
  std::vector<std::string> allowed_hosts, allowed_origins;
};

// A boolean option's value: 1/true/yes/on or 0/false/no/off (any case); anything else throws
// std::invalid_argument naming the option.
bool parse_bool_option(const std::string& option, const std::string& value);

ServerConfig parse_server_config(const std::vector<std::string>& args);
// Checks the combination and reads the token file; throws std::invalid_argument. A non-loopback
// host needs a token and TLS (--tls-cert/--tls-key), or --insecure; --tls-cert and --tls-key
// come together. Opens no socket (the refusal comes before any bind).
void finalize_server_config(ServerConfig& config);
bool is_loopback(const std::string& host);
extern const char* kServeHelp;

}  // namespace eelab::server
