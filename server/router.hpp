#pragma once
// Routes (method, path pattern) to handlers. Patterns are literal segments and {name}
// parameters, e.g. "/api/v1/runs/{id}/samples". A path that matches with another method gets
// 405 with an Allow header; no match gets 404 — both as problem documents.
// A route added with Where::io_thread is quick and never waits (health, version): the server
// answers it on the io thread; every other route runs on the blocking pool (http_server.hpp).

#include <functional>
#include <string>
#include <vector>

#include "server/http_message.hpp"

namespace eelab::server {

using Handler = std::function<HttpResponse(HttpRequest&)>;

class Router {
 public:
  enum class Where { blocking_pool, io_thread };
  void add(const std::string& method, const std::string& pattern, Handler handler, Where where = Where::blocking_pool);
  // Whether the route `request` goes to was added with Where::io_thread.
  bool runs_on_io_thread(const HttpRequest& request) const;
  // Handler for paths no route matches (e.g. static files); 404 when unset.
  void fallback(Handler handler) { fallback_ = std::move(handler); }
  HttpResponse dispatch(HttpRequest& request) const;

 private:
  struct Route {
    std::string method;
    std::vector<std::string> segments;
    Handler handler;
    Where where;
  };
  // The route for the request's method and path (literal segments win), or null.
  const Route* find(const std::vector<std::string>& segs, const std::string& method) const;
  static std::vector<std::string> split(const std::string& path);
  static bool match(const Route& r, const std::vector<std::string>& segs, HttpRequest* req);
  std::vector<Route> routes_;
  Handler fallback_;
};

}  // namespace eelab::server
