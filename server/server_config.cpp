#include "server/server_config.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "api/input_file.hpp"

namespace eelab::server {

const char* kServeHelp = R"(Usage: eelab serve [options]

Runs the REST server (and the dashboard's static files). Every option also reads from an
environment variable (EELAB_HOST, EELAB_PORT, ...); the command line wins.

  --host ADDR             listen address (127.0.0.1). Any other address needs --auth-token-file
                          and --tls-cert/--tls-key, or --insecure
  --port N                TCP port, 0 for an ephemeral one (8080); the port is printed on stdout
  --db FILE               SQLite run store (./eelab.db)
  --web-root DIR          static dashboard files (./web if present)
  --workers N             simulation threads (hardware concurrency); 0 with a PostgreSQL --db:
                          a front end, its runs go to the shared queue for `eelab worker`
  --io-threads N          HTTP threads (2)
  --blocking-threads N    threads for handlers that wait on the store or a session (4)
  --max-queued N          queued runs before 503 + Retry-After (256)
  --max-connections N     open connections before 503 (1024)
  --body-limit BYTES      request body limit, 413 above it (1048576)
  --auth-token-file FILE  bearer token required on POST, PATCH, DELETE
  --auth-reads            require the token on GET as well
  --tls-cert FILE         PEM certificate (chain) file: HTTPS and WSS on --port, TLS 1.2 or later;
                          plain HTTP is then refused. Needs --tls-key
  --tls-key FILE          PEM private key of --tls-cert (unencrypted)
  --insecure              allow a non-loopback address without a token, or with a token but
                          without TLS (the token then crosses the network in clear text)
  --allowed-hosts LIST    Host names accepted besides loopback and the bound address, comma-
                          separated ("*": any); others get 403 (DNS rebinding)
  --allowed-origins LIST  origins (http://name:port) allowed to POST/PATCH/DELETE and open streams
                          besides the server's own; cross-site requests get 403
  --finish-on-stop        on SIGINT/SIGTERM finish running runs instead of cancelling them
  --max-sessions N        paced (realtime_factor) sessions at once before 429 (256)
  --max-sweeps N          sweeps running at once, each on --workers threads; later ones queue (1)
  --max-pending-sweeps N  queued + running sweeps before 503 (32)
  --max-session-s S       a paced session is stopped after S seconds (3600)
  --max-paused-s S        a paused session is stopped after S seconds (600)
  --event-poll-ms MS      streams of runs run elsewhere (workers) hear of changes through the
                          store's events (PostgreSQL: LISTEN/NOTIFY) and re-read them every MS
                          in case one was missed (5000)
  --stall-timeout-s S     a stream client that reads nothing for S seconds is closed with 1008 (10)
  --list-cache-mb MB      memory for written run-list pages, kept while the SQLite store has not
                          changed (32; 0: every page is read from the store)
)";

namespace {

// A bearer token is some tens of bytes; a longer file (or a device such as /dev/zero) is not one.
constexpr std::size_t kMaxTokenFileBytes = 64 * 1024;

long to_long(const std::string& opt, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno || x < lo || x > hi)
    throw std::invalid_argument(opt + " = \"" + v + "\": must be an integer in " + std::to_string(lo) + ".." +
                                std::to_string(hi));
  return x;
}

std::vector<std::string> split_list(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream ss(v);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

bool parse_bool_option(const std::string& option, const std::string& value) {
  std::string v = value;
  for (auto& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  throw std::invalid_argument(option + " = \"" + value + "\": must be one of 1, true, yes, on, 0, false, no, off");
}

bool is_loopback(const std::string& host) { return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0; }

ServerConfig parse_server_config(const std::vector<std::string>& args) {
  ServerConfig c;
  struct Opt {
    const char* flag;
    const char* env;
    bool takes_value;
  };
  const std::vector<Opt> opts = {
      {"--host", "EELAB_HOST", true},
      {"--port", "EELAB_PORT", true},
      {"--db", "EELAB_DB", true},
      {"--web-root", "EELAB_WEB_ROOT", true},
      {"--workers", "EELAB_WORKERS", true},
      {"--io-threads", "EELAB_IO_THREADS", true},
      {"--max-queued", "EELAB_MAX_QUEUED", true},
      {"--max-connections", "EELAB_MAX_CONNECTIONS", true},
      {"--body-limit", "EELAB_BODY_LIMIT", true},
      {"--auth-token-file", "EELAB_AUTH_TOKEN_FILE", true},
      {"--auth-reads", "EELAB_AUTH_READS", false},
      {"--insecure", "EELAB_INSECURE", false},
      {"--tls-cert", "EELAB_TLS_CERT", true},
      {"--tls-key", "EELAB_TLS_KEY", true},
      {"--finish-on-stop", "EELAB_FINISH_ON_STOP", false},
      {"--max-sessions", "EELAB_MAX_SESSIONS", true},
      {"--max-session-s", "EELAB_MAX_SESSION_S", true},
      {"--max-paused-s", "EELAB_MAX_PAUSED_S", true},
      {"--stall-timeout-s", "EELAB_STALL_TIMEOUT_S", true},
      {"--max-sweeps", "EELAB_MAX_SWEEPS", true},
      {"--max-pending-sweeps", "EELAB_MAX_PENDING_SWEEPS", true},
      {"--blocking-threads", "EELAB_BLOCKING_THREADS", true},
      {"--allowed-hosts", "EELAB_ALLOWED_HOSTS", true},
      {"--allowed-origins", "EELAB_ALLOWED_ORIGINS", true},
      {"--event-poll-ms", "EELAB_EVENT_POLL_MS", true},
      {"--list-cache-mb", "EELAB_LIST_CACHE_MB", true},
  };
  // `name` is the flag, or the environment variable the value came from.
  auto apply = [&c](const std::string& flag, const std::string& v, const std::string& name) {
    if (flag == "--host") c.host = v;
    else if (flag == "--port") c.port = static_cast<unsigned short>(to_long(flag, v, 0, 65535));
    else if (flag == "--db") c.db_path = v;
    else if (flag == "--web-root") c.web_root = v;
    else if (flag == "--workers") c.workers = static_cast<int>(to_long(flag, v, 0, 256));
    else if (flag == "--io-threads") c.io_threads = static_cast<int>(to_long(flag, v, 1, 64));
    else if (flag == "--max-queued") c.max_queued = static_cast<int>(to_long(flag, v, 1, 1000000));
    else if (flag == "--max-connections") c.max_connections = static_cast<int>(to_long(flag, v, 1, 100000));
    else if (flag == "--body-limit") c.body_limit = static_cast<std::size_t>(to_long(flag, v, 1024, 1L << 30));
    else if (flag == "--auth-token-file") c.auth_token_file = v;
    else if (flag == "--auth-reads") c.auth_reads = parse_bool_option(name, v);
    else if (flag == "--insecure") c.insecure = parse_bool_option(name, v);
    else if (flag == "--tls-cert") c.tls_cert_file = v;
    else if (flag == "--tls-key") c.tls_key_file = v;
    else if (flag == "--finish-on-stop") c.finish_on_stop = parse_bool_option(name, v);
    else if (flag == "--blocking-threads") c.blocking_threads = static_cast<int>(to_long(flag, v, 1, 256));
    else if (flag == "--allowed-hosts") c.allowed_hosts = split_list(v);
    else if (flag == "--allowed-origins") c.allowed_origins = split_list(v);
    else if (flag == "--max-sessions") c.max_sessions = static_cast<int>(to_long(flag, v, 1, 100000));
    else if (flag == "--max-session-s") c.max_paced_lifetime_s = static_cast<int>(to_long(flag, v, 1, 86400 * 7));
    else if (flag == "--event-poll-ms") c.event_poll_ms = static_cast<int>(to_long(flag, v, 50, 3'600'000));
    else if (flag == "--list-cache-mb") c.list_cache_mb = static_cast<int>(to_long(flag, v, 0, 4096));
    else if (flag == "--max-paused-s") c.max_paused_s = static_cast<int>(to_long(flag, v, 1, 86400));
    else if (flag == "--max-sweeps") c.max_sweeps = static_cast<int>(to_long(flag, v, 1, 64));
    else if (flag == "--max-pending-sweeps") c.max_pending_sweeps = static_cast<int>(to_long(flag, v, 1, 10000));
    else if (flag == "--stall-timeout-s") c.stall_timeout_s = static_cast<int>(to_long(flag, v, 1, 3600));
  };
  for (const auto& o : opts)
    if (const char* e = std::getenv(o.env)) apply(o.flag, e, o.env);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const Opt* found = nullptr;
    for (const auto& o : opts)
      if (a == o.flag) found = &o;
    if (!found) throw std::invalid_argument("unknown option \"" + a + "\" (see eelab serve --help)");
    if (found->takes_value) {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      apply(a, args[++i], a);
    } else {
      apply(a, "1", a);
    }
  }
  if (c.workers < 0) c.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (c.workers == 0 && c.db_path.rfind("postgresql://", 0) != 0 && c.db_path.rfind("postgres://", 0) != 0)
    throw std::invalid_argument(
        "--workers 0 (a front end: `eelab worker` processes run its runs) needs a shared "
        "PostgreSQL store, --db postgresql://…; with --db \"" +
        c.db_path + "\" no one would run them");
  return c;
}

void finalize_server_config(ServerConfig& c) {
  if (!c.auth_token_file.empty()) {
    api::InputFile in = api::read_input_file(c.auth_token_file, kMaxTokenFileBytes);
    if (!in.ok())
      throw std::invalid_argument("--auth-token-file = \"" + c.auth_token_file + "\": cannot read it (" + in.error +
                                  ")");
    std::string t = std::move(in.text);
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
    if (t.size() < 16) throw std::invalid_argument("--auth-token-file: the token must have at least 16 characters");
    c.auth_token = t;
  }
  if (c.tls_cert_file.empty() != c.tls_key_file.empty())
    throw std::invalid_argument(c.tls_cert_file.empty()
                                    ? "--tls-key needs --tls-cert FILE (the certificate of the key)"
                                    : "--tls-cert needs --tls-key FILE (the certificate's private key)");
  if (!is_loopback(c.host) && c.auth_token.empty() && !c.insecure)
    throw std::invalid_argument("--host = \"" + c.host +
                                "\" is not a loopback address: give --auth-token-file FILE, or --insecure to run "
                                "without authentication");
  if (!is_loopback(c.host) && !c.auth_token.empty() && !c.tls() && !c.insecure)
    throw std::invalid_argument("--host = \"" + c.host +
                                "\" is not a loopback address: the bearer token would cross the network in clear "
                                "text; give --tls-cert FILE --tls-key FILE (HTTPS), or --insecure to accept clear "
                                "text (e.g. behind a TLS proxy on the same machine)");
  if (c.auth_reads && c.auth_token.empty()) throw std::invalid_argument("--auth-reads needs --auth-token-file");
}

}  // namespace eelab::server
