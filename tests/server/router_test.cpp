// Routing, 404/405 and the Allow header (server/router.hpp); target parsing (server/http_message.hpp).
#include "server/router.hpp"

#include <gtest/gtest.h>

using namespace eelab::server;

namespace {
HttpRequest req(const std::string& method, const std::string& path) {
  HttpRequest r;
  r.method = method;
  r.path = path;
  return r;
}
HttpResponse named(const std::string& name) {
  HttpResponse r;
  r.body = name;
  return r;
}
}  // namespace

TEST(Router, MatchesParametersAndPrefersLiterals) {
  Router router;
  router.add("GET", "/api/v1/runs/{id}", [](HttpRequest& r) { return named("run:" + r.params["id"]); });
  router.add("GET", "/api/v1/runs/export", [](HttpRequest&) { return named("export"); });
  router.add("DELETE", "/api/v1/runs/{id}", [](HttpRequest& r) { return named("delete:" + r.params["id"]); });
  auto a = req("GET", "/api/v1/runs/abc");
  EXPECT_EQ(router.dispatch(a).body, "run:abc");
  auto b = req("GET", "/api/v1/runs/export");
  EXPECT_EQ(router.dispatch(b).body, "export");
  auto c = req("DELETE", "/api/v1/runs/x1");
  EXPECT_EQ(router.dispatch(c).body, "delete:x1");
}

// Only routes added with Where::io_thread are answered there; the others go to the blocking pool.
TEST(Router, WhereARouteRuns) {
  Router router;
  router.add(
      "GET", "/api/v1/health", [](HttpRequest&) { return named("ok"); }, Router::Where::io_thread);
  router.add("GET", "/api/v1/runs/{id}", [](HttpRequest&) { return named("run"); });
  EXPECT_TRUE(router.runs_on_io_thread(req("GET", "/api/v1/health")));
  EXPECT_TRUE(router.runs_on_io_thread(req("HEAD", "/api/v1/health")));
  EXPECT_FALSE(router.runs_on_io_thread(req("POST", "/api/v1/health")));  // a 405 is made on the pool
  EXPECT_FALSE(router.runs_on_io_thread(req("GET", "/api/v1/runs/x")));
  EXPECT_FALSE(router.runs_on_io_thread(req("GET", "/nowhere")));
}

TEST(Router, WrongMethodIs405WithAllow) {
  Router router;
  router.add("GET", "/api/v1/runs/{id}", [](HttpRequest&) { return named("g"); });
  router.add("PATCH", "/api/v1/runs/{id}", [](HttpRequest&) { return named("p"); });
  auto r = req("PUT", "/api/v1/runs/1");
  const auto resp = router.dispatch(r);
  EXPECT_EQ(resp.status, 405);
  EXPECT_EQ(resp.content_type, "application/problem+json");
  ASSERT_EQ(resp.headers.size(), 1u);
  EXPECT_EQ(resp.headers[0].first, "Allow");
  EXPECT_EQ(resp.headers[0].second, "GET, HEAD, PATCH");
}

TEST(Router, UnknownPathIs404OrFallback) {
  Router router;
  router.add("GET", "/api/v1/health", [](HttpRequest&) { return named("h"); });
  auto r = req("GET", "/api/v1/nothing");
  EXPECT_EQ(router.dispatch(r).status, 404);
  router.fallback([](HttpRequest&) { return named("static"); });
  EXPECT_EQ(router.dispatch(r).body, "static");
}

TEST(ParseTarget, DecodesPathAndQuery) {
  std::string path;
  std::map<std::string, std::string> q;
  ASSERT_TRUE(parse_target("/api/v1/runs?sort=-cot&tag=a%20b&q=x+y&empty=&flag", path, q));
  EXPECT_EQ(path, "/api/v1/runs");
  EXPECT_EQ(q["sort"], "-cot");
  EXPECT_EQ(q["tag"], "a b");
  EXPECT_EQ(q["q"], "x y");
  EXPECT_EQ(q["empty"], "");
  EXPECT_TRUE(q.count("flag"));
  EXPECT_FALSE(parse_target("/a%2", path, q));
  EXPECT_FALSE(parse_target("/a?x=%zz", path, q));
  ASSERT_TRUE(parse_target("/%2e%2e/secret", path, q));
  EXPECT_EQ(path, "/../secret");  // decoded; StaticFiles refuses it
}
