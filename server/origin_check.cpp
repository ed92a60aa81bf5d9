#include "server/origin_check.hpp"

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <cctype>

namespace eelab::server {

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The name of a Host value: "[::1]:8080" → "::1", "localhost:8080" → "localhost".
std::string host_name(const std::string& host) {
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    return close == std::string::npos ? host : host.substr(1, close - 1);
  }
  const auto colon = host.find(':');
  return colon == std::string::npos ? host : host.substr(0, colon);
}

// "localhost", or an IP literal in 127.0.0.0/8 or ::1 (not a name that starts with "127.").
bool loopback_name(const std::string& name) {
  if (name == "localhost") return true;
  boost::system::error_code ec;
  const auto addr = boost::asio::ip::make_address(name, ec);
  return !ec && addr.is_loopback();
}

bool is_wildcard(const std::string& addr) { return addr == "0.0.0.0" || addr == "::" || addr.empty(); }

bool listed(const std::vector<std::string>& list, const std::string& value) {
  return std::any_of(list.begin(), list.end(), [&](const std::string& x) { return x == "*" || lower(x) == value; });
}

HttpResponse forbidden(const std::string& title, const std::string& detail) {
  return problem_response(403, title, detail, "/problems/forbidden");
}

}  // namespace

std::optional<HttpResponse> check_host(const ServerConfig& config, const HttpRequest& req) {
  const std::string host = lower(req.header("host"));
  if (host.empty()) return std::nullopt;  // HTTP/1.0 without Host: nothing to rebind
  if (is_wildcard(config.host) && config.allowed_hosts.empty()) return std::nullopt;
  const std::string name = host_name(host);
  if (loopback_name(name) || name == lower(config.host) || listed(config.allowed_hosts, name)) return std::nullopt;
  return forbidden("Host not allowed", "Host \"" + req.header("host") +
                                           "\" is not a name of this server (loopback names, " + config.host +
                                           ", or --allowed-hosts)");
}

std::optional<HttpResponse> check_origin(const ServerConfig& config, const HttpRequest& req, bool upgrade) {
  const bool writes = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" || req.method == "DELETE";
  if (!writes && !upgrade) return std::nullopt;
  const auto it = req.headers.find("origin");
  if (it == req.headers.end()) return std::nullopt;
  const std::string origin = lower(it->second);
  const std::string host = lower(req.header("host"));
  if (!host.empty() && (origin == "http://" + host || origin == "https://" + host)) return std::nullopt;
  if (listed(config.allowed_origins, origin)) return std::nullopt;
  return forbidden("Cross-site request refused", "Origin \"" + it->second + "\" is not this server's origin (http://" +
                                                     req.header("host") + ") nor in --allowed-origins");
}

}  // namespace eelab::server
