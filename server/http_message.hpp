#pragma once
// Plain HTTP request/response values. Handlers take and return these, so they can be tested
// without sockets; server/http_session.cpp converts to and from Boost.Beast messages.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/problem.hpp"

namespace eelab::server {

struct HttpRequest {
  std::string method;                          // "GET", "POST", ...
  std::string path;                            // decoded path without the query, e.g. "/api/v1/runs/abc"
  std::map<std::string, std::string> query;    // decoded query parameters (last one wins)
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
  std::map<std::string, std::string> params;  // path parameters filled by the router

  std::string header(const std::string& lower_name) const;
  std::optional<std::string> query_value(const std::string& name) const;
};

// A body made in pieces: each call appends the next piece (some tens of KiB) to `piece` and
// returns false once the body has ended. Called one call at a time, off the io threads.
using BodyChunks = std::function<bool(std::string& piece)>;

struct HttpResponse {
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string content_type = "application/json";
  std::string body;
  // When set, the body is these pieces instead of `body`, sent with chunked transfer encoding
  // as they are made (a large export never sits whole in memory).
  BodyChunks chunks;

  void set_header(const std::string& name, const std::string& value);
};

HttpResponse json_response(int status, const nlohmann::json& body);
// The whole body of a response: `body`, or every piece of `chunks` (tests, the fuzz target).
std::string whole_body(HttpResponse& response);
// An optional value in a response document: the value, or null.
template <class T>
nlohmann::json json_or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
HttpResponse problem_response(const api::Problem& problem);
// 426 for a plain GET of a WebSocket endpoint (with the Upgrade and Connection headers).
HttpResponse upgrade_required(const HttpRequest& req);
// A problem with just a status, a title and a detail.
HttpResponse problem_response(int status, const std::string& title, const std::string& detail,
                              const std::string& type = "about:blank");

// application/json or any +json media type (parameters such as charset ignored).
bool is_json_body(const HttpRequest& req);
HttpResponse unsupported_media_type(const HttpRequest& req);  // 415 naming the Content-Type sent
// The JSON body of a POST/PATCH, or the 415/400 answer that refuses it.
std::optional<HttpResponse> read_json_body(const HttpRequest& req, nlohmann::json& body);

// Splits "path?query" and percent-decodes both; returns false on a malformed escape.
bool parse_target(const std::string& target, std::string& path, std::map<std::string, std::string>& query);

}  // namespace eelab::server
