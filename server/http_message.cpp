#include "server/http_message.hpp"

#include <cctype>

#include "api/json_text.hpp"

namespace eelab::server {

std::string HttpRequest::header(const std::string& lower_name) const {
  auto it = headers.find(lower_name);
  return it == headers.end() ? std::string() : it->second;
}

std::optional<std::string> HttpRequest::query_value(const std::string& name) const {
  auto it = query.find(name);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

void HttpResponse::set_header(const std::string& name, const std::string& value) {
  for (auto& [k, v] : headers)
    if (k == name) {
      v = value;
      return;
    }
  headers.emplace_back(name, value);
}

HttpResponse json_response(int status, const nlohmann::json& body) {
  HttpResponse r;
  r.status = status;
  r.body = api::dump_json_text(body);
  return r;
}

std::string whole_body(HttpResponse& r) {
  if (!r.chunks) return r.body;
  std::string all;
  while (r.chunks(all)) {
  }
  return all;
}

HttpResponse problem_response(const api::Problem& problem) {
  HttpResponse r;
  r.status = problem.status;
  r.content_type = "application/problem+json";
  r.body = api::dump_json_text(problem.to_json());
  return r;
}

HttpResponse problem_response(int status, const std::string& title, const std::string& detail,
                              const std::string& type) {
  api::Problem p;
  p.type = type;
  p.title = title;
  p.status = status;
  p.detail = detail;
  return problem_response(p);
}

namespace {
int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool decode(const std::string& in, std::string& out, bool plus_is_space) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      const int h = hex(in[i + 1]), l = hex(in[i + 2]);
      if (h < 0 || l < 0) return false;
      out.push_back(static_cast<char>(h * 16 + l));
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  return true;
}
}  // namespace

bool parse_target(const std::string& target, std::string& path, std::map<std::string, std::string>& query) {
  const auto q = target.find('?');
  if (!decode(target.substr(0, q), path, false)) return false;
  query.clear();
  if (q == std::string::npos) return true;
  const std::string qs = target.substr(q + 1);
  std::size_t i = 0;
  while (i <= qs.size()) {
    std::size_t amp = qs.find('&', i);
    if (amp == std::string::npos) amp = qs.size();
    const std::string part = qs.substr(i, amp - i);
    if (!part.empty()) {
      const auto eq = part.find('=');
      std::string k, v;
      if (!decode(part.substr(0, eq), k, true)) return false;
      if (eq != std::string::npos && !decode(part.substr(eq + 1), v, true)) return false;
      query[k] = v;
    }
    i = amp + 1;
  }
  return true;
}

bool is_json_body(const HttpRequest& req) {
  std::string ct = req.header("content-type");
  for (auto& c : ct) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto semi = ct.find(';');
  std::string base = ct.substr(0, semi);
  while (!base.empty() && base.back() == ' ') base.pop_back();
  return base == "application/json" || (base.size() > 5 && base.compare(base.size() - 5, 5, "+json") == 0);
}

HttpResponse unsupported_media_type(const HttpRequest& req) {
  const std::string ct = req.header("content-type");
  return problem_response(
      415, "Unsupported media type",
      "the body must be application/json, got " + (ct.empty() ? std::string("no Content-Type") : "\"" + ct + "\""),
      "/problems/unsupported-media-type");
}

std::optional<HttpResponse> read_json_body(const HttpRequest& req, nlohmann::json& body) {
  if (!is_json_body(req)) return unsupported_media_type(req);
  api::JsonText t = api::parse_json_text(req.body);
  if (!t.ok()) return problem_response(api::malformed_json(t.error));
  body = std::move(t.value);
  return std::nullopt;
}

HttpResponse upgrade_required(const HttpRequest& req) {
  auto resp = problem_response(426, "Upgrade required", "GET " + req.path + " is a WebSocket endpoint");
  resp.set_header("Upgrade", "websocket");
  resp.set_header("Connection", "Upgrade");
  return resp;
}

}  // namespace eelab::server
