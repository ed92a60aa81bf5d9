// Host and Origin checks (server/origin_check.hpp) and strict boolean options (issue 11, items
// 15 and 16). The cases are the attacks named in the issue: a rebound DNS name, a cross-site
// POST, and an empty or unclear boolean in the environment.
#include "server/origin_check.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace eelab::server;

namespace {
HttpRequest req(const std::string& method, const std::string& host, const std::string& origin = "") {
  HttpRequest r;
  r.method = method;
  r.path = "/api/v1/runs";
  if (!host.empty()) r.headers["host"] = host;
  if (!origin.empty()) r.headers["origin"] = origin;
  return r;
}
}  // namespace

TEST(OriginCheck, HostMustNameThisServer) {
  ServerConfig c;  // 127.0.0.1
  for (const char* ok : {"127.0.0.1:8080", "localhost", "LOCALHOST:1", "[::1]:8080", "127.0.0.2", ""})
    EXPECT_FALSE(check_host(c, req("GET", ok)).has_value()) << ok;
  for (const char* bad : {"evil.example", "evil.example:8080", "127.0.0.1.evil.example", "localhost.evil.example"}) {
    const auto r = check_host(c, req("GET", bad));
    ASSERT_TRUE(r.has_value()) << bad;
    EXPECT_EQ(r->status, 403);
  }
  c.allowed_hosts = {"lab.example"};
  EXPECT_FALSE(check_host(c, req("GET", "lab.example:443")).has_value());
  c.allowed_hosts = {"*"};
  EXPECT_FALSE(check_host(c, req("GET", "anything")).has_value());
  ServerConfig wild;
  wild.host = "0.0.0.0";  // the machine's names are unknown: checked only with --allowed-hosts
  EXPECT_FALSE(check_host(wild, req("GET", "evil.example")).has_value());
  wild.allowed_hosts = {"lab.example"};
  EXPECT_TRUE(check_host(wild, req("GET", "evil.example")).has_value());
}

TEST(OriginCheck, StateChangingRequestsAndUpgradesNeedTheirOwnOrigin) {
  ServerConfig c;
  EXPECT_FALSE(check_origin(c, req("POST", "127.0.0.1:8080"), false).has_value());  // no Origin: a script
  EXPECT_FALSE(check_origin(c, req("POST", "127.0.0.1:8080", "http://127.0.0.1:8080"), false).has_value());
  EXPECT_FALSE(check_origin(c, req("GET", "127.0.0.1:8080", "http://evil.example"), false).has_value());  // reads pass
  for (const char* m : {"POST", "PUT", "PATCH", "DELETE"})
    EXPECT_TRUE(check_origin(c, req(m, "127.0.0.1:8080", "http://evil.example"), false).has_value()) << m;
  EXPECT_TRUE(check_origin(c, req("GET", "127.0.0.1:8080", "http://evil.example"), true).has_value());  // upgrade
  EXPECT_TRUE(check_origin(c, req("POST", "127.0.0.1:8080", "null"), false).has_value());  // sandboxed page
  EXPECT_TRUE(check_origin(c, req("POST", "127.0.0.1:8080", "http://127.0.0.1:9999"), false).has_value());
  c.allowed_origins = {"http://dash.example"};
  EXPECT_FALSE(check_origin(c, req("POST", "127.0.0.1:8080", "http://dash.example"), false).has_value());
}

TEST(ServerConfig, BooleansAreStrict) {
  for (const char* t : {"1", "true", "TRUE", "yes", "on"}) EXPECT_TRUE(parse_bool_option("X", t)) << t;
  for (const char* f : {"0", "false", "No", "off"}) EXPECT_FALSE(parse_bool_option("X", f)) << f;
  for (const char* bad : {"", "2", "maybe", "tru", " true"})
    EXPECT_THROW(parse_bool_option("X", bad), std::invalid_argument) << bad;
  ::setenv("EELAB_INSECURE", "", 1);
  EXPECT_THROW(parse_server_config({}), std::invalid_argument);
  ::setenv("EELAB_INSECURE", "off", 1);
  EXPECT_FALSE(parse_server_config({}).insecure);
  ::unsetenv("EELAB_INSECURE");
  EXPECT_TRUE(parse_server_config({"--insecure"}).insecure);
}
