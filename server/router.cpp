#include "server/router.hpp"

#include <set>

namespace eelab::server {

std::vector<std::string> Router::split(const std::string& path) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '/') {
      ++i;
      continue;
    }
    const auto j = path.find('/', i);
    out.push_back(path.substr(i, j == std::string::npos ? std::string::npos : j - i));
    i = j == std::string::npos ? path.size() : j;
  }
  return out;
}

void Router::add(const std::string& method, const std::string& pattern, Handler handler, Where where) {
  routes_.push_back({method, split(pattern), std::move(handler), where});
}

const Router::Route* Router::find(const std::vector<std::string>& segs, const std::string& method) const {
  // Literal routes first, so "/runs/export" wins over "/runs/{id}".
  const Route* best = nullptr;
  int best_literals = -1;
  for (const auto& r : routes_) {
    if (!match(r, segs, nullptr)) continue;
    if (r.method != method && !(method == "HEAD" && r.method == "GET")) continue;
    int literals = 0;
    for (const auto& s : r.segments) literals += !(s.size() > 2 && s.front() == '{');
    if (literals > best_literals) {
      best = &r;
      best_literals = literals;
    }
  }
  return best;
}

bool Router::runs_on_io_thread(const HttpRequest& request) const {
  const Route* r = find(split(request.path), request.method);
  return r && r->where == Where::io_thread;
}

bool Router::match(const Route& r, const std::vector<std::string>& segs, HttpRequest* req) {
  if (r.segments.size() != segs.size()) return false;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& p = r.segments[i];
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      if (req) req->params[p.substr(1, p.size() - 2)] = segs[i];
    } else if (p != segs[i]) {
      return false;
    }
  }
  return true;
}

HttpResponse Router::dispatch(HttpRequest& request) const {
  const auto segs = split(request.path);
  if (const Route* best = find(segs, request.method)) {
    match(*best, segs, &request);
    return best->handler(request);
  }
  std::set<std::string> allowed;
  for (const auto& r : routes_)
    if (match(r, segs, nullptr)) allowed.insert(r.method);
  if (!allowed.empty()) {
    if (allowed.count("GET")) allowed.insert("HEAD");
    std::string allow;
    for (const auto& m : allowed) allow += (allow.empty() ? "" : ", ") + m;
    auto resp = problem_response(405, "Method not allowed",
                                 request.method + " is not allowed on " + request.path + "; allowed: " + allow);
    resp.set_header("Allow", allow);
    return resp;
  }
  if (fallback_) return fallback_(request);
  return problem_response(404, "Not found", "no resource at " + request.path);
}

}  // namespace eelab::server
