#pragma once
// Routes (method, path pattern) to handlers. Patterns are literal segments and {name}
// parameters, e.g. "/api/v1/runs/{id}/samples". A path that matches with another method gets
// 405 with an Allow header; no match gets 404 — both as problem documents.

#include <functional>
#include <string>
#include <vector>

#include "server/http_message.hpp"

namespace eelab::server {

using Handler = std::function<HttpResponse(HttpRequest&)>;

class Router {
 public:
  void add(const std::string& method, const std::string& pattern, Handler handler);
  // Handler for paths no route matches (e.g. static files); 404 when unset.
  void fallback(Handler handler) { fallback_ = std::move(handler); }
  HttpResponse dispatch(HttpRequest& request) const;

 private:
  struct Route {
    std::string method;
    std::vector<std::string> segments;
    Handler handler;
  };
  static std::vector<std::string> split(const std::string& path);
  static bool match(const Route& r, const std::vector<std::string>& segs, HttpRequest* req);
  std::vector<Route> routes_;
  Handler fallback_;
};

}  // namespace eelab::server
